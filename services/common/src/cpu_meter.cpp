#include "pls4d/service/cpu_meter.hpp"

#include <ctime>

namespace pls4d::service {

void CpuMeter::frame() {
  const double now = processMs();
  if (frames_ == 0) first_ms_ = now;
  last_ms_ = now;
  ++frames_;
}

double CpuMeter::msPerFrame() const {
  return frames_ > 1 ? (last_ms_ - first_ms_) / static_cast<double>(frames_ - 1) : 0.0;
}

double CpuMeter::processMs() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}

}  // namespace pls4d::service
