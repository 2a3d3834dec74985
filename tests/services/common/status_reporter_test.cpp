// StatusReporter over DDS (loopback, test domain): what a worker says about itself on
// pls4d/status, as `pls4d status` reads it.
#include "pls4d/service/status_reporter.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <optional>
#include <thread>

#include "pls4d/service/sample_guard.hpp"
#include "pls4d/service/service_node.hpp"
#include "pls4d/core/error.hpp"

namespace pls4d::service {
namespace {

CommonOptions testOptions(const std::string& sensor) {
  CommonOptions o;
  o.domain = 17;
  o.sensor_id = sensor + "-" + std::to_string(::getpid());  // parallel test processes stay apart
  o.status_period_ms = 100;
  return o;
}

// The newest status of `service` that satisfies `ok`, or nullopt after 5 s.
template <typename Pred>
std::optional<transport::InstanceSample<transport::ServiceStatus>> waitFor(
    transport::Reader<transport::ServiceStatus>& r, const std::string& sensor, Pred ok) {
  for (int i = 0; i < 100; ++i) {
    for (auto& s : r.readInstances())
      if (s.message.header.sensor_id == sensor && ok(s)) return s;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return std::nullopt;
}

TEST(StatusReporterTest, ReportsReadyThenFramesDoneDroppedAndTheLastError) {
  const auto options = testOptions("reporter");
  ServiceNode node(options);
  auto& reader = node.reader<transport::ServiceStatus>("status");
  StatusReporter status(node, "tracker");
  SampleGuard guard("tracker", &status);
  status.ready();
  ASSERT_TRUE(waitFor(reader, options.sensor_id, [](const auto& s) { return s.message.state == "ready"; }));
  for (std::uint32_t f = 0; f < 3; ++f) {
    guard.run("pls4d/network_output", "08", f, [&] {
      transport::Header h;
      h.sequence = "08";
      h.frame = f;
      status.done(h);
    });
  }
  guard.run("pls4d/network_output", "08", 3, [] { throw Error(ErrorCode::kFormat, "x", std::string(600, 'y')); });
  const auto s = waitFor(reader, options.sensor_id, [](const auto& s) { return s.message.frames_dropped == 1; });
  ASSERT_TRUE(s);
  EXPECT_EQ(s->message.service, "tracker");
  EXPECT_EQ(s->message.pid, static_cast<std::uint32_t>(::getpid()));
  EXPECT_EQ(s->message.frames_processed, 3u);
  EXPECT_EQ(s->message.header.frame, 2u);
  EXPECT_EQ(s->message.state, "ready");
  EXPECT_EQ(s->message.busy_since_ns, 0);
  EXPECT_EQ(s->message.last_error.size(), 255u);  // cut to the IDL's bound, not refused
  EXPECT_EQ(s->message.last_error.rfind("pls4d/network_output (sequence 08, frame 3)", 0), 0u) << s->message.last_error;
  EXPECT_TRUE(s->alive);
}

TEST(StatusReporterTest, AWorkerInsideALongFrameKeepsReportingBusySinceItsStart) {
  const auto options = testOptions("busy");
  ServiceNode node(options);
  auto& reader = node.reader<transport::ServiceStatus>("status");
  StatusReporter status(node, "inference");
  status.ready();
  status.busy();
  const auto first = waitFor(reader, options.sensor_id, [](const auto& s) { return s.message.state == "busy"; });
  ASSERT_TRUE(first);
  // Heartbeats go on while the frame runs: newer stamps, the same start.
  const auto later = waitFor(reader, options.sensor_id, [&](const auto& s) {
    return s.message.stamp_ns > first->message.stamp_ns + 150'000'000;
  });
  ASSERT_TRUE(later);
  EXPECT_EQ(later->message.state, "busy");
  EXPECT_EQ(later->message.busy_since_ns, first->message.busy_since_ns);
  EXPECT_GT(later->message.busy_since_ns, 0);
}

TEST(StatusReporterTest, ACleanExitSaysStoppingAndLeavesTheStatusNotAlive) {
  const auto options = testOptions("exit");
  ServiceNode node(options);
  auto& reader = node.reader<transport::ServiceStatus>("status");
  {
    ServiceNode worker_node(options);
    StatusReporter status(worker_node, "ego_align");
    status.ready();
    ASSERT_TRUE(waitFor(reader, options.sensor_id, [](const auto& s) { return s.message.state == "ready"; }));
  }
  const auto gone = waitFor(reader, options.sensor_id, [](const auto& s) { return !s.alive; });
  ASSERT_TRUE(gone);
  EXPECT_EQ(gone->message.state, "stopping");
}

}  // namespace
}  // namespace pls4d::service
