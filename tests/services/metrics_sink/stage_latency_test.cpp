// metrics_sink's per-stage latency figures and per-frame trace line.
#include <gtest/gtest.h>

#include "stage_latency.hpp"

namespace pls4d::metrics_sink {
namespace {

transport::Header tracedHeader() {
  transport::Header h;
  h.sensor_stamp_ns = 1'000'000'000;
  h.trace = {{"scan_ingest", 1'000'000'000, 1'004'000'000}, {"ego_align", 1'020'100'000, 1'020'300'000}};
  return h;
}

TEST(StageLatencyTest, TraceLineGivesEachStagesReceiptAndPublishAfterTheSensorStamp) {
  EXPECT_EQ(StageLatency::formatTrace(tracedHeader(), 1'031'250'000),
            "scan_ingest 0.0-4.0, ego_align 20.1-20.3, sink 31.2 ms");
}

TEST(StageLatencyTest, PercentilesComeFromTheTraces) {
  StageLatency latency;
  latency.add(tracedHeader(), 1'030'000'000);
  const auto j = latency.toJson();
  ASSERT_EQ(j["stages"].size(), 2u);
  EXPECT_EQ(j["stages"][1]["stage"], "ego_align");
  EXPECT_NEAR(j["stages"][1]["latency_ms_p50"].get<double>(), 20.3, 0.5);
  EXPECT_NEAR(j["end_to_end_ms_p50"].get<double>(), 30.0, 0.5);
  EXPECT_EQ(j["frames"], 1);
}

}  // namespace
}  // namespace pls4d::metrics_sink
