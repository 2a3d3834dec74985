#pragma once
#include <string>

namespace pls4d::scan_ingest {

// How a SemanticKITTI-layout sequence is replayed; values in config/scan_ingest.yaml.
struct IngestOptions {
  double rate_hz = 10.0;              // publish rate; 0 = as fast as the pipeline takes it (backpressure)
  double wait_for_readers_s = 10.0;   // wait this long for a raw_scan reader before starting
  bool publish_ground_truth = true;   // publish labels/ when the sequence has them
  // Readers of pls4d/ground_truth to wait for (also up to wait_for_readers_s): metrics_sink,
  // plus inference with the oracle backend. Lossless topics are volatile, so ground truth
  // written before a reader matched is lost (the oracle then times out).
  int ground_truth_readers = 1;
  // At rate 0 only: frames sent ahead of the last one a tracker finished (0: no window, the
  // lossless topics' backpressure alone), and how long a full window waits for progress
  // before the next frame goes anyway (ReplayWindow).
  int max_in_flight = 8;
  int max_in_flight_wait_ms = 5000;
};

// Section `scan_ingest` of the file; Error(kIo/kConfig) naming the file and field.
IngestOptions loadIngestOptions(const std::string& path);

}  // namespace pls4d::scan_ingest
