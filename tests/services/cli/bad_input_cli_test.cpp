// Bad input to `pls4d run` and ego_align as a user meets it: a sequence without poses.txt is
// an error in both paths unless identity poses are asked for, and negative counts are refused.
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdlib>
#include <iterator>
#include <vector>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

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

// Absurd coordinates pass the reader (they are finite) but not the validity range: with the
// network, the run that holds them labels every other point exactly as the run in which the
// same points were zeroed (also outside the range), gives them 0 and counts them.
std::vector<std::uint32_t> readLabels(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::vector<std::uint32_t> v((fs::file_size(file)) / 4);
  in.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(v.size() * 4));
  return v;
}

void setPoints(const fs::path& bin, const std::vector<std::array<float, 3>>& xyz) {
  std::fstream f(bin, std::ios::binary | std::ios::in | std::ios::out);
  for (std::size_t i = 0; i < xyz.size(); ++i) {
    f.seekp(static_cast<std::streamoff>(i * 16));
    f.write(reinterpret_cast<const char*>(xyz[i].data()), 12);
  }
}

TEST_F(BadInputCliTest, AbsurdPointsAreDroppedCountedAndChangeNoOtherLabel) {
  const fs::path bin = sequence() / "velodyne" / "000001.bin";
  setPoints(bin, {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}});
  const auto plain = run(pls4d_ + " run --backend network --dataset " + data().string() + " --out " +
                             (tmp_.path() / "zeroed").string(),
                         tmp_.path() / "zeroed.log");
  ASSERT_EQ(plain.rc, 0) << plain.out;
  setPoints(bin, {{1e30f, 0, 0}, {1e10f, 2, 0}, {0, 600, 1}});
  const auto absurd = run(pls4d_ + " run --backend network --dataset " + data().string() + " --out " +
                              (tmp_.path() / "absurd").string(),
                          tmp_.path() / "absurd.log");
  ASSERT_EQ(absurd.rc, 0) << absurd.out;
  EXPECT_NE(absurd.out.find("3 of "), std::string::npos) << absurd.out;  // the frame's log line
  const auto a = readLabels(tmp_.path() / "absurd" / "sequences" / "00" / "predictions" / "000001.label");
  const auto z = readLabels(tmp_.path() / "zeroed" / "sequences" / "00" / "predictions" / "000001.label");
  ASSERT_EQ(a.size(), z.size());
  for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(a[i], 0u) << "point " << i;
  std::size_t differ = 0;
  for (std::size_t i = 0; i < a.size(); ++i) differ += a[i] != z[i] ? 1 : 0;
  EXPECT_EQ(differ, 0u) << "of " << a.size();
  std::ifstream in(tmp_.path() / "absurd" / "metrics.json");
  const auto metrics = nlohmann::json::parse(in);
  EXPECT_EQ(metrics["run"]["invalid_points"]["points"], 3) << metrics.dump();
  EXPECT_EQ(metrics["run"]["invalid_points"]["scans"], 1) << metrics.dump();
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
