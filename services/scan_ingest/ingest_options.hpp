#pragma once
#include <string>

namespace pls4d::scan_ingest {

// How a SemanticKITTI-layout sequence is replayed; values in config/scan_ingest.yaml.
struct IngestOptions {
  double rate_hz = 10.0;              // publish rate; 0 = as fast as the pipeline takes it (backpressure)
  double wait_for_readers_s = 10.0;   // wait this long for a raw_scan reader before starting
  bool publish_ground_truth = true;   // publish labels/ when the sequence has them
};

// Section `scan_ingest` of the file; Error(kIo/kConfig) naming the file and field.
IngestOptions loadIngestOptions(const std::string& path);

}  // namespace pls4d::scan_ingest
