// The streaming services must give exactly what the all-in-one runner gives: both run on the
// same small synthetic sequence (pls4d synth, 512 azimuth steps) and every prediction file must
// be byte-identical. The six services run as processes started by scripts/launch.
#include <unistd.h>

#include <sys/wait.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include <gtest/gtest.h>

#include "pls4d/core/paths.hpp"
#include "pls4d/testing/process.hpp"
#include "pls4d/testing/test_paths.hpp"

namespace fs = std::filesystem;

namespace pls4d {
namespace {

constexpr int kFrames = 5;

using testing::readFile;
int run(const std::string& cmd) { return testing::runShell(cmd); }

class ChainTest : public ::testing::Test {
 protected:
  void SetUp() override {
    bin_ = testing::binaryDir();
    pls4d_ = (bin_ / "services" / "pls4d" / "pls4d").string();
    // A private copy of the configuration: a small synthetic scan, and a feedback timeout no
    // loaded machine reaches (a cut window would rightly differ from the runner).
    config_ = tmp_.path() / "config";
    fs::copy(defaultConfigDir(), config_, fs::copy_options::recursive);
    ASSERT_TRUE(testing::replaceInFile(config_ / "synth.yaml", "azimuth_steps: *[0-9]+", "azimuth_steps: 512"));
    ASSERT_TRUE(testing::replaceInFile(config_ / "stage_services.yaml", "feedback_timeout_ms: *[0-9]+", "feedback_timeout_ms: 120000"));
    dataset_ = tmp_.path() / "data";
  }

  void synth(int sequences) {
    ASSERT_EQ(run(pls4d_ + " synth --out " + dataset_.string() + " --sequences " + std::to_string(sequences) +
                  " --frames " + std::to_string(kFrames) + " --config " + (config_ / "synth.yaml").string() +
                  " > " + (tmp_.path() / "synth.log").string() + " 2>&1"),
              0);
  }

  int runner(const fs::path& out, const std::string& extra = "--backend oracle") {
    return run(pls4d_ + " run --dataset " + dataset_.string() + " --out " + out.string() + " --config " +
               (config_ / "pipeline.yaml").string() + " " + extra + " > " + out.string() + ".log 2>&1");
  }

  // Each test has its own DDS domain (and a per-process partition), so tests that ctest runs in
  // parallel, or other suites on the shared test domain 17, never see each other's samples or
  // slow each other's discovery. `exec setpriv --pdeathsig` ties the launch to this process:
  // if the test dies (timeout, crash), launch gets SIGTERM and stops its services.
  std::string launchCommand(const std::string& sequence, const fs::path& out, const std::string& sensor,
                            int domain, const std::string& extra = "--backend oracle") {
    return "exec setpriv --pdeathsig TERM " + std::string(PLS4D_SOURCE_DIR) + "/scripts/launch --dataset " + dataset_.string() + " --sequence " +
           sequence + " --out " + out.string() + " --build " + bin_.string() + " --config-dir " + config_.string() +
           " --sensor " + sensor + "_" + std::to_string(getpid()) + " --domain " + std::to_string(domain) + " --rate 0 " + extra + " > " +
           out.string() + ".log 2>&1";
  }

  // Every frame written by both, byte for byte.
  void expectIdentical(const fs::path& a, const fs::path& b, const std::string& sequence) {
    for (int f = 0; f < kFrames; ++f) {
      char name[32];
      std::snprintf(name, sizeof name, "%06d.label", f);
      const auto pa = a / "sequences" / sequence / "predictions" / name;
      const auto pb = b / "sequences" / sequence / "predictions" / name;
      ASSERT_TRUE(fs::exists(pa)) << pa;
      ASSERT_TRUE(fs::exists(pb)) << pb << "\n" << readFile(b.string() + ".log");
      EXPECT_TRUE(readFile(pa) == readFile(pb)) << "frame " << f << " of sequence " << sequence << " differs";
    }
  }

  bool hasInstances(const fs::path& out, const std::string& sequence) {
    for (const auto& e : fs::directory_iterator(out / "sequences" / sequence / "predictions")) {
      const std::string bytes = readFile(e.path());
      for (std::size_t i = 0; i + 4 <= bytes.size(); i += 4) {
        std::uint32_t l;
        std::memcpy(&l, bytes.data() + i, 4);
        if ((l >> 16) != 0) return true;
      }
    }
    return false;
  }

  testing::TempDir tmp_{"pls4d-chain"};
  fs::path bin_, config_, dataset_;
  std::string pls4d_;
};

TEST_F(ChainTest, SixServicesGiveBitIdenticalPredictionsToTheAllInOneRunner) {
  synth(1);
  ASSERT_EQ(runner(tmp_.path() / "run"), 0) << readFile(tmp_.path() / "run.log");
  ASSERT_EQ(run(launchCommand("00", tmp_.path() / "services", "chain", 61)), 0)
      << readFile(tmp_.path() / "services.log");
  expectIdentical(tmp_.path() / "run", tmp_.path() / "services", "00");
  EXPECT_TRUE(hasInstances(tmp_.path() / "services", "00")) << "no instance in any frame: a vacuous comparison";
  EXPECT_TRUE(fs::exists(tmp_.path() / "services" / "metrics" / "sequence_00.json"));
}

TEST_F(ChainTest, KalmanTrackerIsAConfigurationChangeAndProducesLabels) {
  synth(1);
  ASSERT_TRUE(testing::replaceInFile(config_ / "tracking.yaml", "tracker: *association", "tracker: kalman"));
  ASSERT_EQ(runner(tmp_.path() / "run"), 0) << readFile(tmp_.path() / "run.log");
  ASSERT_EQ(run(launchCommand("00", tmp_.path() / "services", "kalman", 62)), 0)
      << readFile(tmp_.path() / "services.log");
  EXPECT_NE(readFile(tmp_.path() / "services" / "logs" / "tracker.log").find("tracker kalman"), std::string::npos);
  expectIdentical(tmp_.path() / "run", tmp_.path() / "services", "00");
  EXPECT_TRUE(hasInstances(tmp_.path() / "services", "00"));
}

TEST_F(ChainTest, TwoSensorsAreEachServedByTheirOwnWorkers) {
  synth(2);
  // One runner per stream: a runner given both sequences carries tracker state (the id
  // allocator) from 00 into 01, while sensor b's chain only ever sees 01.
  ASSERT_EQ(runner(tmp_.path() / "run_a", "--backend oracle --sequences 00"), 0) << readFile(tmp_.path() / "run_a.log");
  ASSERT_EQ(runner(tmp_.path() / "run_b", "--backend oracle --sequences 01"), 0) << readFile(tmp_.path() / "run_b.log");
  int rc_a = -1, rc_b = -1;
  std::thread a([&] { rc_a = run(launchCommand("00", tmp_.path() / "a", "sensor_a", 63)); });
  std::thread b([&] { rc_b = run(launchCommand("01", tmp_.path() / "b", "sensor_b", 63)); });
  a.join();
  b.join();
  ASSERT_EQ(rc_a, 0) << readFile(tmp_.path() / "a.log");
  ASSERT_EQ(rc_b, 0) << readFile(tmp_.path() / "b.log");
  expectIdentical(tmp_.path() / "run_a", tmp_.path() / "a", "00");
  expectIdentical(tmp_.path() / "run_b", tmp_.path() / "b", "01");
  EXPECT_FALSE(fs::exists(tmp_.path() / "a" / "sequences" / "01")) << "sensor a's sink saw sensor b's stream";
  EXPECT_FALSE(fs::exists(tmp_.path() / "b" / "sequences" / "00")) << "sensor b's sink saw sensor a's stream";
  const std::string each = "processed " + std::to_string(kFrames) + " frames";
  for (const char* who : {"a", "b"})
    for (const char* stage : {"inference", "tracker"})
      EXPECT_NE(readFile(tmp_.path() / who / "logs" / (std::string(stage) + ".log")).find(each), std::string::npos)
          << stage << " of sensor " << who << " did not process exactly its own " << kFrames << " frames";
}

// A frame that cannot be read (its .bin truncated) is dropped by scan_ingest, which goes on;
// the sink gives it up after lost_frame_timeout_ms, names it, writes a report that says it is
// incomplete, and the launch ends non-zero naming the frame. (It used to hang: scan_ingest
// stopped at the bad frame, unnoticed, and the sink waited for --frames forever.)
TEST_F(ChainTest, AnUnreadableFrameIsReportedLostAndTheRestArrives) {
  synth(1);
  ASSERT_TRUE(testing::replaceInFile(config_ / "stage_services.yaml", "lost_frame_timeout_ms: *[0-9]+", "lost_frame_timeout_ms: 1500"));
  const auto bin = dataset_ / "sequences" / "00" / "velodyne" / "000001.bin";
  fs::resize_file(bin, fs::file_size(bin) - 6);
  const int rc = run(launchCommand("00", tmp_.path() / "services", "lost", 66));
  const std::string log = readFile(tmp_.path() / "services.log");
  EXPECT_EQ(rc, 3) << log;
  EXPECT_NE(log.find("sequence 00 frame 1 lost"), std::string::npos) << log;
  const std::string report = readFile(tmp_.path() / "services" / "metrics" / "sequence_00.json");
  EXPECT_NE(report.find("\"complete\": false"), std::string::npos) << report;
  EXPECT_NE(report.find("\"lost_frames\": [\n    1\n  ]"), std::string::npos) << report;
  for (int f : {0, 2, 3, 4}) {
    char name[32];
    std::snprintf(name, sizeof name, "%06d.label", f);
    EXPECT_TRUE(fs::exists(tmp_.path() / "services" / "sequences" / "00" / "predictions" / name)) << name;
  }
}

// One ground-truth frame with a label id the dev kit does not know: that frame is not scored,
// every other one is, and the report and the exit status say so. (It used to stay pending and
// be retried with every later frame, which then failed too: the report covered 1 frame.)
TEST_F(ChainTest, ABadGroundTruthFrameSpoilsNoOther) {
  synth(1);
  const auto label = dataset_ / "sequences" / "00" / "labels" / "000001.label";
  std::string bytes = readFile(label);
  const std::uint32_t unknown = 0xFFFFu;  // not in learning_map
  std::memcpy(bytes.data(), &unknown, 4);
  std::ofstream(label, std::ios::binary) << bytes;
  const int rc = run(launchCommand("00", tmp_.path() / "services", "badgt", 67));
  EXPECT_EQ(rc, 3) << readFile(tmp_.path() / "services.log");
  const std::string report = readFile(tmp_.path() / "services" / "metrics" / "sequence_00.json");
  EXPECT_NE(report.find("\"frames\": " + std::to_string(kFrames - 1)), std::string::npos) << report;
  EXPECT_NE(report.find("\"complete\": false"), std::string::npos) << report;
}

TEST_F(ChainTest, NetworkBackendGivesBitIdenticalPredictionsToo) {
  synth(1);
  // The shipped model, which reads the remission: the volume message carries it to the service.
  std::string checkpoint = (fs::path(defaultConfigDir()) / "model" / "cpu_small_remission.pt").string();
  if (!fs::exists(checkpoint)) {
    // A tiny random-weight model: one training step through the trainer's checkpoint writer.
    const auto model_dir = tmp_.path() / "model";
    ASSERT_EQ(run(pls4d_ + " train --dataset " + dataset_.string() + " --sequences 00 --model tiny_test --iterations 1 "
                  "--no-resume --out " + model_dir.string() + " > " + (tmp_.path() / "train.log").string() + " 2>&1"),
              0)
        << readFile(tmp_.path() / "train.log");
    checkpoint = (model_dir / "model.pt").string();
    ASSERT_TRUE(fs::exists(checkpoint)) << readFile(tmp_.path() / "train.log");
  }
  const std::string backend = "--backend network --checkpoint " + checkpoint;
  ASSERT_EQ(runner(tmp_.path() / "run", backend), 0) << readFile(tmp_.path() / "run.log");
  ASSERT_EQ(run(launchCommand("00", tmp_.path() / "services", "network", 64, backend)), 0)
      << readFile(tmp_.path() / "services.log");
  expectIdentical(tmp_.path() / "run", tmp_.path() / "services", "00");
}

}  // namespace
}  // namespace pls4d
