// Bad input to `pls4d run` and ego_align as a user meets it: a sequence without poses.txt is
// an error in both paths unless identity poses are asked for, and negative counts are refused.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "pls4d/testing/process.hpp"
#include "pls4d/testing/test_paths.hpp"

namespace fs = std::filesystem;

namespace pls4d {
namespace {

using Result = testing::CommandResult;
Result run(const std::string& cmd, const fs::path& log) { return testing::runLogged(cmd, log); }

class BadInputCliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    pls4d_ = (testing::binaryDir() / "services" / "pls4d" / "pls4d").string();
    ASSERT_EQ(run(pls4d_ + " synth --out " + data().string() + " --sequences 1 --frames 2", tmp_.path() / "synth.log").rc,
              0);
  }
  fs::path data() const { return tmp_.path() / "data"; }
  fs::path sequence() const { return data() / "sequences" / "00"; }
  Result runner(const std::string& extra) {
    return run(pls4d_ + " run --dataset " + data().string() + " --out " + (tmp_.path() / "out").string() +
                   " --backend oracle " + extra,
               tmp_.path() / "run.log");
  }

  testing::TempDir tmp_;
  std::string pls4d_;
};

TEST_F(BadInputCliTest, RunWithoutPosesIsAnErrorNamingTheFile) {
  fs::remove(sequence() / "poses.txt");
  const auto r = runner("");
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_NE(r.out.find((sequence() / "poses.txt").string()), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("--identity-poses"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(tmp_.path() / "out" / "metrics.json"));
}

TEST_F(BadInputCliTest, RunWithoutPosesRunsWhenIdentityIsAskedFor) {
  fs::remove(sequence() / "poses.txt");
  const auto r = runner("--identity-poses");
  EXPECT_EQ(r.rc, 0) << r.out;
  EXPECT_NE(r.out.find("identity poses"), std::string::npos) << r.out;  // and says so
  EXPECT_TRUE(fs::exists(tmp_.path() / "out" / "metrics.json"));
}

TEST_F(BadInputCliTest, RunChecksEveryPoseBeforeTheFirstFrame) {
  // Frame 1's rotation scaled by 2: not rigid. Reported at start, naming poses.txt and the frame,
  // before any prediction is written.
  std::ifstream in(sequence() / "poses.txt");
  std::string first, second;
  std::getline(in, first);
  std::getline(in, second);
  in.close();
  std::ofstream(sequence() / "poses.txt") << first << "\n2 0 0 0 0 2 0 0 0 0 2 0\n";
  const auto r = runner("");
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_NE(r.out.find("poses.txt"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("frame 1"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(tmp_.path() / "out" / "sequences")) << "predictions were written before the check";
}

TEST_F(BadInputCliTest, ARerunIntoAnEarlierOutNeedsOverwrite) {
  ASSERT_EQ(runner("--max-frames 1").rc, 0);
  const auto refused = runner("--max-frames 1");
  EXPECT_EQ(refused.rc, 2) << refused.out;
  EXPECT_NE(refused.out.find("--overwrite"), std::string::npos) << refused.out;
  const auto again = runner("--max-frames 1 --overwrite");
  EXPECT_EQ(again.rc, 0) << again.out;
}

TEST_F(BadInputCliTest, NegativeMaxFramesIsRefused) {
  const auto r = runner("--max-frames -3");
  EXPECT_NE(r.rc, 0);
  EXPECT_NE(r.out.find("--max-frames"), std::string::npos) << r.out;
}

TEST_F(BadInputCliTest, EgoAlignWithoutPosesFailsAtStartNamingTheFile) {
  fs::remove(sequence() / "poses.txt");
  const auto ego_align = testing::binaryDir() / "services" / "ego_align" / "ego_align";
  // Fails before it joins DDS: no domain or reader needed.
  const auto r = run(ego_align.string() + " " + sequence().string(), tmp_.path() / "ego.log");
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_NE(r.out.find((sequence() / "poses.txt").string()), std::string::npos) << r.out;
}

TEST_F(BadInputCliTest, ScanIngestWithoutAnyReaderFailsNamingTheTopic) {
  const auto config = tmp_.path() / "scan_ingest.yaml";
  std::ofstream(config) << "scan_ingest:\n  wait_for_readers_s: 1.0\n";
  const auto scan_ingest = testing::binaryDir() / "services" / "scan_ingest" / "scan_ingest";
  const auto r = run(scan_ingest.string() + " " + sequence().string() + " --ingest-config " + config.string() +
                         " --domain 71 --sensor no_reader_" + std::to_string(getpid()),
                     tmp_.path() / "ingest.log");
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_NE(r.out.find("pls4d/raw_scan"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("no reader"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace pls4d
