#include "pls4d/service/stage_timer.hpp"

#include "pls4d/core/error.hpp"

namespace pls4d::service {

std::int64_t nowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

void StageTimer::received() {
  received_ns_ = nowNs();
  start_ = std::chrono::steady_clock::now();
}

transport::StageTiming StageTimer::finish(transport::Header& out) {
  if (received_ns_ == 0) throw Error(ErrorCode::kInvalidArgument, stage_, "StageTimer::finish before received");
  const auto end = std::chrono::steady_clock::now();
  const auto published = nowNs();
  // The IDL bounds the trace at 16 stages; drop the oldest rather than fail a frame.
  if (out.trace.size() >= 16) out.trace.erase(out.trace.begin());
  out.trace.push_back({stage_, received_ns_, published});
  transport::StageTiming timing;
  timing.header = out;
  timing.stage = stage_;
  timing.processing_ms = std::chrono::duration<double, std::milli>(end - start_).count();
  timing.latency_ms = static_cast<double>(published - out.sensor_stamp_ns) * 1e-6;
  received_ns_ = 0;
  return timing;
}

}  // namespace pls4d::service
