#include "pls4d/service/cpu_meter.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

namespace pls4d::service {
namespace {

// Spins until the process has used `ms` more CPU milliseconds.
void burn(double ms) {
  const double until = CpuMeter::processMs() + ms;
  volatile double x = 1.0;
  while (CpuMeter::processMs() < until) x = x * 1.0000001 + 1e-9;
}

TEST(CpuMeterTest, CountsCpuPerFrameFromTheFirstFrameOn) {
  CpuMeter meter;
  EXPECT_EQ(meter.msPerFrame(), 0.0);
  burn(30.0);  // start-up: before the first frame, not counted
  meter.frame();
  EXPECT_EQ(meter.msPerFrame(), 0.0);  // one frame: no interval yet
  for (int i = 0; i < 3; ++i) {
    burn(10.0);
    meter.frame();
  }
  EXPECT_GE(meter.msPerFrame(), 10.0);
  EXPECT_LT(meter.msPerFrame(), 25.0);  // the 30 ms before the first frame are left out
}

TEST(CpuMeterTest, WaitingCostsNoCpu) {
  CpuMeter meter;
  meter.frame();
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  meter.frame();
  EXPECT_LT(meter.msPerFrame(), 20.0);
}

}  // namespace
}  // namespace pls4d::service
