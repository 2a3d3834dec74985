#include <thread>

#include <gtest/gtest.h>

#include "pls4d/core/error.hpp"
#include "pls4d/service/stage_timer.hpp"

namespace pls4d::service {
namespace {

TEST(StageTimerTest, AppendsItsStageToTheTraceAndMeasuresProcessing) {
  transport::Header h;
  h.sensor_id = "s";
  h.sensor_stamp_ns = nowNs();
  h.trace = {{"scan_ingest", 1, 2}};
  StageTimer timer("ego_align");
  timer.received();
  std::this_thread::sleep_for(std::chrono::milliseconds(5));
  const auto timing = timer.finish(h);
  ASSERT_EQ(h.trace.size(), 2u);
  EXPECT_EQ(h.trace.back().stage, "ego_align");
  EXPECT_LE(h.trace.back().received_ns, h.trace.back().published_ns);
  EXPECT_EQ(timing.stage, "ego_align");
  EXPECT_GE(timing.processing_ms, 5.0);
  // Latency spans at least the processing (two clocks: allow 0.1 ms between them).
  EXPECT_GE(timing.latency_ms + 0.1, timing.processing_ms);
  EXPECT_EQ(timing.header.trace, h.trace);
}

TEST(StageTimerTest, FinishWithoutReceivedIsAnError) {
  transport::Header h;
  StageTimer timer("x");
  EXPECT_THROW(timer.finish(h), Error);
}

TEST(StageTimerTest, TraceStaysWithinTheIdlBound) {
  transport::Header h;
  for (int i = 0; i < 16; ++i) h.trace.push_back({"s" + std::to_string(i), i, i});
  StageTimer timer("last");
  timer.received();
  timer.finish(h);
  ASSERT_EQ(h.trace.size(), 16u);
  EXPECT_EQ(h.trace.front().stage, "s1");
  EXPECT_EQ(h.trace.back().stage, "last");
}

}  // namespace
}  // namespace pls4d::service
