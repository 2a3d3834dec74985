#include "pls4d/service/health.hpp"

#include <gtest/gtest.h>

namespace pls4d::service {
namespace {

constexpr std::int64_t kSecond = 1'000'000'000;
constexpr std::int64_t kNow = 1000 * kSecond;

transport::InstanceSample<transport::ServiceStatus> worker(const std::string& service, const std::string& state = "ready",
                                                           bool alive = true) {
  transport::InstanceSample<transport::ServiceStatus> s;
  s.message.header.sensor_id = "lidar";
  s.message.service = service;
  s.message.host = "h";
  s.message.pid = 100;
  s.message.state = state;
  s.message.started_ns = kNow - 60 * kSecond;
  s.message.stamp_ns = kNow - kSecond / 2;
  s.alive = alive;
  return s;
}

std::vector<transport::InstanceSample<transport::ServiceStatus>> wholeChain() {
  std::vector<transport::InstanceSample<transport::ServiceStatus>> v;
  for (const char* s : {"metrics_sink", "tracker", "inference", "volume_sampler", "ego_align", "scan_ingest"})
    v.push_back(worker(s));
  return v;
}

const WorkerHealth& find(const std::vector<WorkerHealth>& all, const std::string& service) {
  for (const auto& w : all)
    if (w.status.service == service) return w;
  throw std::runtime_error("no " + service);
}

TEST(HealthTest, AWholeChainIsOkAndListedInPipelineOrder) {
  const auto all = assessHealth(wholeChain(), kNow, HealthOptions{});
  ASSERT_EQ(all.size(), 6u);
  EXPECT_EQ(all.front().status.service, "scan_ingest");
  EXPECT_EQ(all.back().status.service, "metrics_sink");
  for (const auto& w : all) EXPECT_EQ(w.health, Health::kOk) << w.status.service << ": " << w.reason;
}

TEST(HealthTest, AServiceNeverSeenIsMissingForItsSensor) {
  auto seen = wholeChain();
  seen.erase(seen.begin() + 1);  // no tracker
  const auto all = assessHealth(seen, kNow, HealthOptions{});
  ASSERT_EQ(all.size(), 6u);
  EXPECT_EQ(find(all, "tracker").health, Health::kMissing);
  EXPECT_EQ(find(all, "tracker").status.header.sensor_id, "lidar");
}

TEST(HealthTest, LostLivelinessIsDeadAndACleanExitIsStopped) {
  auto seen = wholeChain();
  seen[1].alive = false;  // tracker: killed or frozen
  seen[2].alive = false;  // inference: exited, saying so first
  seen[2].message.state = "stopping";
  const auto all = assessHealth(seen, kNow, HealthOptions{});
  EXPECT_EQ(find(all, "tracker").health, Health::kDead);
  EXPECT_EQ(find(all, "inference").health, Health::kStopped);
}

TEST(HealthTest, BusyOrWaitingPastTheLimitIsStuckAndNamesTheFrame) {
  auto seen = wholeChain();
  seen[2].message.state = "busy";  // inference
  seen[2].message.busy_since_ns = kNow - 11 * kSecond;
  seen[2].message.header.frame = 41;
  seen[3].message.state = "waiting";  // volume_sampler, within the limit
  seen[3].message.busy_since_ns = kNow - 3 * kSecond;
  const auto all = assessHealth(seen, kNow, HealthOptions{});
  const auto& inference = find(all, "inference");
  EXPECT_EQ(inference.health, Health::kStuck);
  EXPECT_NE(inference.reason.find("busy for 11.0 s after frame 41"), std::string::npos) << inference.reason;
  EXPECT_EQ(find(all, "volume_sampler").health, Health::kOk);
}

TEST(HealthTest, AnOldLastStatusIsSilent) {
  auto seen = wholeChain();
  seen[0].message.stamp_ns = kNow - 30 * kSecond;
  EXPECT_EQ(find(assessHealth(seen, kNow, HealthOptions{}), "metrics_sink").health, Health::kSilent);
}

TEST(HealthTest, ARestartedWorkerHidesTheOneItReplaced) {
  auto seen = wholeChain();
  auto old = worker("tracker", "busy", /*alive=*/false);
  old.message.pid = 99;
  old.message.started_ns = kNow - 120 * kSecond;
  seen.push_back(old);
  const auto all = assessHealth(seen, kNow, HealthOptions{});
  ASSERT_EQ(all.size(), 6u);
  EXPECT_EQ(find(all, "tracker").status.pid, 100u);
  EXPECT_EQ(find(all, "tracker").health, Health::kOk);
}

TEST(HealthTest, EachSensorIsJudgedOnItsOwn) {
  auto seen = wholeChain();
  auto other = worker("tracker");
  other.message.header.sensor_id = "rear";
  seen.push_back(other);
  const auto all = assessHealth(seen, kNow, HealthOptions{});
  std::size_t rear_missing = 0;
  for (const auto& w : all)
    if (w.status.header.sensor_id == "rear" && w.health == Health::kMissing) ++rear_missing;
  EXPECT_EQ(rear_missing, 5u);  // every stage but its tracker
  EXPECT_EQ(all.size(), 12u);
}

}  // namespace
}  // namespace pls4d::service
