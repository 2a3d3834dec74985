#pragma once
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "pls4d/core/label_config.hpp"
#include "pls4d/metrics/sequence_scorer.hpp"
#include "stage_latency.hpp"

namespace pls4d::metrics_sink {

// What the sink keeps per sequence (the scoring of its frames and its stage latency) and the
// report it writes when the sequence ends: REPORT_DIR/sequence_<id>.json (sensor, sequence,
// timing, metrics) and .txt (the metric tables and the latency table). The stage latency of the
// whole stream (every sequence so far, in the order they came) goes with each report into
// REPORT_DIR/stream.json and .txt: a replay of several sequences is one run of the chain.
class SequenceReports {
 public:
  SequenceReports(LabelConfig labels, metrics::MetricsOptions options, std::string sensor, std::string report_dir);

  metrics::SequenceScorer& scorer(const SequenceId& id) { return state(id).scorer; }
  StageLatency& latency(const SequenceId& id) { return state(id).latency; }
  const StageLatency& streamLatency() const { return stream_; }
  // A scan's trace (received by the sink at `received_ns`), a late feedback, a skipped scan:
  // counted in its sequence's latency and the stream's.
  void addTrace(const SequenceId& id, const transport::Header& header, std::int64_t received_ns);
  void countLate(const SequenceId& id);
  void countSkipped(const SequenceId& id, FrameIndex frame);
  // Points of a scan dropped by the validity range (reported per sequence).
  void countInvalid(const SequenceId& id, std::size_t points);
  // Writes the report files (pls4d::Error kIo naming the file when it cannot) and returns the
  // text, for the console. `lost`: the sequence's frames given up as lost or not scored,
  // `tail_lost`: frames after its last one that never came; with either, the report says it
  // is incomplete.
  std::string write(const SequenceId& id, const std::vector<FrameIndex>& lost = {}, std::size_t tail_lost = 0);

 private:
  struct State {
    metrics::SequenceScorer scorer;
    StageLatency latency;
    std::size_t invalid_points = 0, scans_with_invalid = 0;
  };
  State& state(const SequenceId& id);

  LabelConfig labels_;
  metrics::MetricsOptions options_;
  std::string sensor_, report_dir_;
  std::map<SequenceId, std::unique_ptr<State>> sequences_;
  std::vector<SequenceId> order_;  // sequences in the order they came
  StageLatency stream_;
};

}  // namespace pls4d::metrics_sink
