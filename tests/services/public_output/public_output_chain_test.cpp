// The public output as other software sees it: scripts/launch (the public_output service) and
// `pls4d run --publish/--record` put the same labelled points on rt/pls4d/labelled_points and
// into MCAP recordings, with labels equal to the prediction files; the recordings are decoded by
// @mcap/core and Foxglove's ROS 2 CDR reader (tests/node), live samples by a ROS-shaped DDS
// subscriber; and a subscriber that never reads changes nothing.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "pls4d/core/paths.hpp"
#include "pls4d/interop/labelled_points.hpp"
#include "pls4d/testing/node_tools.hpp"
#include "pls4d/testing/process.hpp"
#include "pls4d/testing/test_paths.hpp"
#include "pls4d/transport/environment.hpp"
#include "pls4d/transport/participant.hpp"
#include "pls4d/transport/qos.hpp"
#include "pls4d/transport/reader.hpp"
#include "pls4d/transport/topic.hpp"
#include "pls4d/transport/waitset.hpp"

namespace fs = std::filesystem;

namespace pls4d {
namespace {

constexpr int kFrames = 5;

using testing::readFile;
int run(const std::string& cmd) { return testing::runShell(cmd); }

std::vector<std::uint32_t> readLabelFile(const fs::path& p) {
  const std::string bytes = readFile(p);
  std::vector<std::uint32_t> labels(bytes.size() / 4);
  std::memcpy(labels.data(), bytes.data(), labels.size() * 4);
  return labels;
}

class PublicOutputChainTest : public ::testing::Test {
 protected:
  void SetUp() override {
    bin_ = testing::binaryDir();
    pls4d_ = (bin_ / "services" / "pls4d" / "pls4d").string();
    config_ = tmp_.path() / "config";
    fs::copy(defaultConfigDir(), config_, fs::copy_options::recursive);
    ASSERT_TRUE(testing::replaceInFile(config_ / "synth.yaml", "azimuth_steps: *[0-9]+", "azimuth_steps: 512"));
    ASSERT_TRUE(testing::replaceInFile(config_ / "stage_services.yaml", "feedback_timeout_ms: *[0-9]+", "feedback_timeout_ms: 120000"));
    dataset_ = tmp_.path() / "data";
    ASSERT_EQ(run(pls4d_ + " synth --out " + dataset_.string() + " --sequences 1 --frames " + std::to_string(kFrames) +
                  " --config " + (config_ / "synth.yaml").string() + " > " + (tmp_.path() / "synth.log").string() +
                  " 2>&1"),
              0);
  }

  // The run reads config_ through PLS4D_CONFIG_DIR (qos.yaml, public_output.yaml).
  int runner(const fs::path& out, const std::string& extra) {
    return run("PLS4D_CONFIG_DIR=" + config_.string() + " " + pls4d_ + " run --dataset " + dataset_.string() +
               " --out " + out.string() + " --config " + (config_ / "pipeline.yaml").string() +
               " --public-output-config " + (config_ / "public_output.yaml").string() + " --backend oracle " + extra +
               " > " + out.string() + ".log 2>&1");
  }
  int launch(const fs::path& out, int domain, const std::string& extra) {
    return run("exec setpriv --pdeathsig TERM " + std::string(PLS4D_SOURCE_DIR) + "/scripts/launch --dataset " +
               dataset_.string() + " --sequence 00 --out " + out.string() + " --build " + bin_.string() +
               " --config-dir " + config_.string() + " --sensor public_" + std::to_string(getpid()) + " --domain " +
               std::to_string(domain) + " --rate 0 --backend oracle " + extra + " > " + out.string() + ".log 2>&1");
  }

  // node check_mcap.js --labels all, parsed.
  nlohmann::json decodeRecording(const fs::path& mcap) {
    const std::string cmd = testing::nodeExecutable() + " " + testing::nodeToolsDir() + "/check_mcap.js " + mcap.string() +
                            " --labels all > " + mcap.string() + ".json 2> " + mcap.string() + ".err";
    EXPECT_EQ(run(cmd), 0) << "node check_mcap.js failed (scripts/setup installs tests/node): "
                           << readFile(mcap.string() + ".err");
    return nlohmann::json::parse(readFile(mcap.string() + ".json"), nullptr, false);
  }

  void expectRecordingMatchesPredictions(const nlohmann::json& summary, const fs::path& out) {
    ASSERT_FALSE(summary.is_discarded());
    const auto& points = summary["topics"]["/pls4d/labelled_points"];
    ASSERT_EQ(points["count"].get<int>(), kFrames);
    const auto& messages = points["messages"];
    for (int f = 0; f < kFrames; ++f) {
      char name[32];
      std::snprintf(name, sizeof name, "%06d.label", f);
      const auto expected = readLabelFile(out / "sequences" / "00" / "predictions" / name);
      const auto got = messages[f]["labels"].get<std::vector<std::uint32_t>>();
      EXPECT_EQ(got.size(), expected.size()) << "frame " << f;
      EXPECT_TRUE(got == expected) << "frame " << f << ": labels differ from " << name;
      EXPECT_EQ(messages[f]["frame_id"], "velodyne");
    }
    EXPECT_EQ(summary["topics"]["/pls4d/instances"]["count"].get<int>(), kFrames);
  }

  testing::TempDir tmp_{"pls4d-public"};
  fs::path bin_, config_, dataset_;
  std::string pls4d_;
};

TEST_F(PublicOutputChainTest, RecordingsOfRunAndLaunchDecodeAsRos2WithThePredictedLabels) {
  PLS4D_REQUIRE_NODE_TOOLS();
  ASSERT_EQ(runner(tmp_.path() / "run", "--record " + (tmp_.path() / "run.mcap").string()), 0)
      << readFile(tmp_.path() / "run.log");
  ASSERT_EQ(launch(tmp_.path() / "svc", 72, "--record " + (tmp_.path() / "svc.mcap").string()), 0)
      << readFile(tmp_.path() / "svc.log");
  const auto run_summary = decodeRecording(tmp_.path() / "run.mcap");
  const auto svc_summary = decodeRecording(tmp_.path() / "svc.mcap");
  expectRecordingMatchesPredictions(run_summary, tmp_.path() / "run");
  expectRecordingMatchesPredictions(svc_summary, tmp_.path() / "svc");
  // Same library call on both paths: the same instances, ids, boxes and velocities. Only the
  // stamps differ: the run's are times.txt, a replay's the time scan_ingest sent each scan.
  const auto without_times = [](nlohmann::json messages) {
    for (auto& m : messages) m.erase("stamp"), m.erase("log_time"), m.erase("publish_time");
    return messages;
  };
  EXPECT_EQ(without_times(run_summary["topics"]["/pls4d/instances"]["messages"]),
            without_times(svc_summary["topics"]["/pls4d/instances"]["messages"]));
  bool any_instance = false;
  // at(): check_mcap.js writes each message's instance "count" (and ids); a const operator[]
  // on a key it does not write is undefined, and read as "no instance" under ASan.
  for (const auto& m : svc_summary.at("topics").at("/pls4d/instances").at("messages"))
    any_instance = any_instance || m.at("count").get<int>() > 0;
  EXPECT_TRUE(any_instance) << "no instance in any scan: a vacuous comparison";
}

// A ROS-shaped subscriber in this process: sensor_msgs::msg::dds_::PointCloud2_ on
// rt/pls4d/labelled_points, default partition, collecting until `count` scans or a deadline.
class Subscriber {
 public:
  Subscriber(std::uint32_t domain, bool reliable, bool read)
      : participant_((transport::prepareTransport(), domain)), topic_(participant_, "rt/pls4d/labelled_points") {
    transport::QosProfile qos;
    qos.reliability = reliable ? transport::Reliability::kReliable : transport::Reliability::kBestEffort;
    qos.history = reliable ? transport::History::kKeepAll : transport::History::kKeepLast;
    qos.depth = 1;
    reader_ = std::make_unique<transport::Reader<transport::PointCloud2>>(topic_, qos);
    if (read) thread_ = std::thread([this] { collect(); });
  }
  ~Subscriber() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
  }
  std::vector<transport::PointCloud2> finish(std::size_t count, std::chrono::seconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        if (got_.size() >= count) break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    stop_ = true;
    if (thread_.joinable()) thread_.join();
    return got_;
  }

 private:
  void collect() {
    transport::WaitSet ws(participant_);
    ws.attach(*reader_);
    while (!stop_) {
      ws.wait(std::chrono::milliseconds(50));
      auto batch = reader_->take(16);
      std::lock_guard<std::mutex> lock(mutex_);
      for (auto& m : batch) got_.push_back(std::move(m));
    }
  }
  transport::Participant participant_;
  transport::Topic<transport::PointCloud2> topic_;
  std::unique_ptr<transport::Reader<transport::PointCloud2>> reader_;
  std::mutex mutex_;
  std::vector<transport::PointCloud2> got_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

void expectCloudsMatchPredictions(const std::vector<transport::PointCloud2>& clouds, const fs::path& out) {
  ASSERT_EQ(clouds.size(), static_cast<std::size_t>(kFrames));
  for (int f = 0; f < kFrames; ++f) {
    char name[32];
    std::snprintf(name, sizeof name, "%06d.label", f);
    const auto expected = readLabelFile(out / "sequences" / "00" / "predictions" / name);
    ASSERT_EQ(clouds[f].width, expected.size()) << "frame " << f;
    std::vector<std::uint32_t> got(expected.size());
    for (std::size_t i = 0; i < got.size(); ++i) got[i] = interop::labelledPointAt(clouds[f], i).label;
    EXPECT_TRUE(got == expected) << "frame " << f;
    EXPECT_EQ(clouds[f].header.frame_id, "velodyne");
  }
}

TEST_F(PublicOutputChainTest, LiveSubscriberGetsEveryScanFromRunPublishAndFromLaunch) {
  // reliable: the option qos.yaml offers for a subscriber that must not miss a scan (the
  // default, best effort, may drop one under load, which would make this test flaky).
  ASSERT_TRUE(testing::replaceInFile(config_ / "qos.yaml", "public:\n    reliability: best_effort\n    history: keep_last\n    depth: 1",
                "public:\n    reliability: reliable\n    history: keep_all\n    max_samples: 8\n"
                "    max_instances: 1\n    max_samples_per_instance: 8\n    max_blocking_time_ms: 10000"));
  {
    Subscriber sub(73, true, true);
    ASSERT_EQ(runner(tmp_.path() / "run", "--publish --domain 73 --publish-wait-readers 1"), 0)
        << readFile(tmp_.path() / "run.log");
    expectCloudsMatchPredictions(sub.finish(kFrames, std::chrono::seconds(20)), tmp_.path() / "run");
  }
  {
    Subscriber sub(74, true, true);
    ASSERT_EQ(launch(tmp_.path() / "svc", 74, ""), 0) << readFile(tmp_.path() / "svc.log");
    expectCloudsMatchPredictions(sub.finish(kFrames, std::chrono::seconds(20)), tmp_.path() / "svc");
  }
}

TEST_F(PublicOutputChainTest, ASubscriberThatNeverReadsChangesNothing) {
  // What makes it so: the shipped public profile never waits for a subscriber.
  const auto qos = transport::loadTransportConfig((config_ / "qos.yaml").string()).topicProfile("labelled_points");
  ASSERT_EQ(qos.reliability, transport::Reliability::kBestEffort);
  ASSERT_EQ(qos.history, transport::History::kKeepLast);
  ASSERT_EQ(launch(tmp_.path() / "alone", 75, ""), 0) << readFile(tmp_.path() / "alone.log");
  {
    Subscriber stuck(76, false, false);  // matches the best-effort writer, never takes a sample
    ASSERT_EQ(launch(tmp_.path() / "stuck", 76, ""), 0) << readFile(tmp_.path() / "stuck.log");
  }
  for (int f = 0; f < kFrames; ++f) {
    char name[32];
    std::snprintf(name, sizeof name, "%06d.label", f);
    EXPECT_EQ(readFile(tmp_.path() / "alone" / "sequences" / "00" / "predictions" / name),
              readFile(tmp_.path() / "stuck" / "sequences" / "00" / "predictions" / name))
        << "frame " << f;
  }
  EXPECT_NE(readFile(tmp_.path() / "stuck" / "logs" / "public_output.log").find("published 5 scans"),
            std::string::npos);
}

}  // namespace
}  // namespace pls4d
