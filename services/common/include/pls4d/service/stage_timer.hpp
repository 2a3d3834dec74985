#pragma once
#include <chrono>
#include <cstdint>
#include <string>

#include "pls4d/transport/messages.hpp"

namespace pls4d::service {

// CLOCK_REALTIME nanoseconds, the clock of all header stamps.
std::int64_t nowNs();

// Per-stage timing of one frame: received() when the input arrives, finish() just before
// publishing; finish appends this stage to the output header's trace and returns the
// StageTiming message (processing time, sensor-stamp-to-publish latency).
class StageTimer {
 public:
  explicit StageTimer(std::string stage) : stage_(std::move(stage)) {}
  void received();
  transport::StageTiming finish(transport::Header& out);
  const std::string& stage() const { return stage_; }

 private:
  std::string stage_;
  std::int64_t received_ns_ = 0;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace pls4d::service
