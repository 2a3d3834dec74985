#pragma once
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "latency_histogram.hpp"
#include "pls4d/transport/messages.hpp"

namespace pls4d::metrics_sink {

// Per-stage figures of a sequence from the stage traces of the labelled scans: processing
// (publish - receipt in the stage) and latency (sensor stamp to the stage's publish), plus the
// end-to-end latency at the sink.
class StageLatency {
 public:
  void add(const transport::Header& header, std::int64_t received_ns);
  // One frame's trace as one line, each stage's receipt and publish in ms after the sensor stamp
  // ("ego_align 20.1-20.3"), for the debug log: the percentiles alone do not show which wait a
  // frame's latency went to.
  static std::string formatTrace(const transport::Header& header, std::int64_t received_ns);
  void countLate() { ++late_; }
  // A scan the sampler skipped (the chain was behind): scored (all label 0) and listed, but not in
  // the latency and throughput figures, which describe the scans the chain processed.
  void countSkipped(FrameIndex frame) { skipped_.push_back(frame); }
  std::size_t frames() const { return static_cast<std::size_t>(end_to_end_ms_.count()); }
  nlohmann::json toJson() const;
  std::string formatTable() const;

 private:
  std::vector<std::string> order_;  // stages in pipeline order
  // Fixed memory per stage, not one value per frame: the sink runs for days.
  std::map<std::string, LatencyHistogram> processing_ms_, latency_ms_;
  LatencyHistogram end_to_end_ms_;
  std::size_t late_ = 0;
  std::vector<FrameIndex> skipped_;
  std::int64_t first_ns_ = 0, last_ns_ = 0;  // receipt of the first and last scan
};


}  // namespace pls4d::metrics_sink
