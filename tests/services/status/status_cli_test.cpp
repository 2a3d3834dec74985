// `pls4d status` as an operator uses it, against real workers (tracker and volume_sampler, which
// wait for input and need no data): every worker listed and ok; a frozen worker is dead to a
// watcher and missing to a new listing; a resumed one is ok again; exit 1 unless all are ok.
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "pls4d/testing/process.hpp"
#include "pls4d/testing/test_paths.hpp"

namespace fs = std::filesystem;

namespace pls4d {
namespace {

constexpr int kDomain = 75;

class StatusCliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    pls4d_ = (testing::binaryDir() / "services" / "pls4d" / "pls4d").string();
    sensor_ = "status_" + std::to_string(getpid());
  }
  void TearDown() override {
    for (const int pid : pids_) {
      ::kill(pid, SIGCONT);
      ::kill(pid, SIGTERM);
    }
  }
  // Starts a service in the background and returns its pid; waits for its "ready" line.
  int start(const std::string& service) {
    const auto bin = testing::binaryDir() / "services" / service / service;
    const auto log = tmp_.path() / (service + ".log");
    const auto pid_file = tmp_.path() / (service + ".pid");
    // (No setpriv --pdeathsig: its parent, this sh, exits at once.) TearDown stops it.
    const std::string cmd = bin.string() + " --domain " + std::to_string(kDomain) +
                            " --sensor " + sensor_ + " >" + log.string() + " 2>&1 & echo $! >" + pid_file.string();
    EXPECT_EQ(testing::runShell(cmd), 0);
    const int pid = std::stoi(testing::readFile(pid_file));
    pids_.push_back(pid);
    for (int i = 0; i < 200 && testing::readFile(log).find("ready:") == std::string::npos; ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    EXPECT_NE(testing::readFile(log).find("ready:"), std::string::npos) << testing::readFile(log);
    return pid;
  }
  std::string statusCommand(const std::string& json, const std::string& extra = "") const {
    return pls4d_ + " status --domain " + std::to_string(kDomain) + " --sensor " + sensor_ +
           " --expect tracker volume_sampler --wait 1.5 --json " + json + " " + extra;
  }
  nlohmann::json list(int* rc, const std::string& extra = "") {
    const auto json = tmp_.path() / "status.json";
    fs::remove(json);
    const auto r = testing::runLogged(statusCommand(json.string(), extra), tmp_.path() / "status.log");
    *rc = r.rc;
    last_output_ = r.out;
    return nlohmann::json::parse(testing::readFile(json));
  }
  static nlohmann::json worker(const nlohmann::json& listing, const std::string& service) {
    for (const auto& w : listing["workers"])
      if (w["service"] == service) return w;
    return {};
  }

  testing::TempDir tmp_;
  std::string pls4d_, sensor_, last_output_;
  std::vector<int> pids_;
};

TEST_F(StatusCliTest, ListsEveryWorkerOkThenAFrozenOneDeadOrMissingThenOkAgain) {
  const int tracker = start("tracker");
  start("volume_sampler");

  int rc = -1;
  auto listing = list(&rc);
  EXPECT_EQ(rc, 0) << last_output_;
  ASSERT_EQ(listing["workers"].size(), 2u) << listing.dump(2);
  for (const auto& w : listing["workers"]) {
    EXPECT_EQ(w["health"], "ok") << w.dump();
    EXPECT_EQ(w["state"], "ready") << w.dump();
    EXPECT_EQ(w["sensor"], sensor_);
    EXPECT_EQ(w["frames_processed"], 0);
  }
  EXPECT_EQ(worker(listing, "tracker")["pid"], tracker);
  EXPECT_NE(last_output_.find("tracker"), std::string::npos) << last_output_;  // the table

  // A watcher that saw the tracker alive sees it die when it freezes (its lease is 3 s).
  const auto watch_json = tmp_.path() / "watch.json";
  const auto watch_pid = tmp_.path() / "watch.pid";
  ASSERT_EQ(testing::runShell(statusCommand(watch_json.string(), "--watch") + " >" +
                              (tmp_.path() / "watch.log").string() + " 2>&1 & echo $! >" + watch_pid.string()),
            0);
  const int watcher = std::stoi(testing::readFile(watch_pid));
  pids_.push_back(watcher);
  std::this_thread::sleep_for(std::chrono::milliseconds(2500));
  ASSERT_EQ(::kill(tracker, SIGSTOP), 0);
  std::string health;
  for (int i = 0; i < 100 && health != "dead"; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    const std::string text = testing::readFile(watch_json);
    if (!text.empty()) health = worker(nlohmann::json::parse(text), "tracker").value("health", "");
  }
  EXPECT_EQ(health, "dead") << testing::readFile(watch_json);

  // A listing started now never hears from it.
  listing = list(&rc);
  EXPECT_EQ(rc, 1) << last_output_;
  EXPECT_EQ(worker(listing, "tracker")["health"], "missing") << listing.dump(2);
  EXPECT_EQ(worker(listing, "volume_sampler")["health"], "ok") << listing.dump(2);

  ASSERT_EQ(::kill(tracker, SIGCONT), 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  listing = list(&rc);
  EXPECT_EQ(rc, 0) << last_output_;
  EXPECT_EQ(worker(listing, "tracker")["health"], "ok") << listing.dump(2);
  ::kill(watcher, SIGINT);
}

TEST_F(StatusCliTest, AChainWithoutItsOtherStagesIsNotHealthy) {
  start("tracker");
  const auto json = tmp_.path() / "all.json";
  const auto r = testing::runLogged(pls4d_ + " status --domain " + std::to_string(kDomain) + " --sensor " + sensor_ +
                                        " --wait 1.5 --json " + json.string(),
                                    tmp_.path() / "all.log");
  EXPECT_EQ(r.rc, 1) << r.out;
  const auto listing = nlohmann::json::parse(testing::readFile(json));
  std::size_t missing = 0;
  for (const auto& w : listing["workers"]) missing += w["health"] == "missing" ? 1 : 0;
  EXPECT_EQ(missing, 5u) << listing.dump(2);  // the six stages but the tracker
  EXPECT_FALSE(listing["healthy"].get<bool>());
}

TEST_F(StatusCliTest, NoWorkerOnTheDomainSaysSoAndFails) {
  const auto r = testing::runLogged(pls4d_ + " status --domain " + std::to_string(kDomain) + " --sensor nobody_" +
                                        std::to_string(getpid()) + " --wait 0.5",
                                    tmp_.path() / "none.log");
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_NE(r.out.find("no pls4d worker"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace pls4d
