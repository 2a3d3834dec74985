// metrics_sink's per-sequence reports.
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "pls4d/core/error.hpp"
#include "pls4d/testing/test_paths.hpp"
#include "sequence_reports.hpp"

namespace pls4d::metrics_sink {
namespace {

std::vector<std::uint32_t> frame() {
  std::vector<std::uint32_t> labels(300, 40);                       // road
  for (std::size_t i = 0; i < 100; ++i) labels[i] = (1u << 16) | 10;  // car, instance 1
  return labels;
}

TEST(SequenceReportsTest, WritesJsonAndTablesForTheSequence) {
  testing::TempDir dir;
  SequenceReports reports(LabelConfig::loadDefault(), metrics::MetricsOptions{}, "lidar", (dir.path() / "r").string());
  for (FrameIndex f = 0; f < 2; ++f) {
    reports.scorer("07").addTruth(f, frame());
    reports.scorer("07").addPrediction(f, frame());
  }
  const std::string text = reports.write("07");
  EXPECT_NE(text.find("LSTQ"), std::string::npos) << text;
  std::ifstream in(dir.path() / "r" / "sequence_07.json");
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j["sensor"], "lidar");
  EXPECT_EQ(j["sequence"], "07");
  EXPECT_TRUE(j.contains("timing"));
  EXPECT_EQ(j["metrics"]["frames"], 2);
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "r" / "sequence_07.txt"));
}

TEST(SequenceReportsTest, CountsPointsOutsideTheValidityRange) {
  testing::TempDir dir;
  SequenceReports reports(LabelConfig::loadDefault(), metrics::MetricsOptions{}, "lidar", (dir.path() / "r").string());
  reports.countInvalid("07", 0);
  reports.countInvalid("07", 3);
  reports.countInvalid("07", 2);
  const std::string text = reports.write("07");
  EXPECT_NE(text.find("validity range (dropped, label 0): 5 in 2 scan(s)"), std::string::npos) << text;
  std::ifstream in(dir.path() / "r" / "sequence_07.json");
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j["invalid_points"]["points"], 5);
  EXPECT_EQ(j["invalid_points"]["scans"], 2);
}

TEST(SequenceReportsTest, ListsTheSkippedScansApartFromTheProcessedOnes) {
  testing::TempDir dir;
  SequenceReports reports(LabelConfig::loadDefault(), metrics::MetricsOptions{}, "lidar", (dir.path() / "r").string());
  transport::Header h;
  h.sequence = "07";
  h.sensor_stamp_ns = 1'000'000'000;
  reports.latency("07").add(h, 1'100'000'000);
  reports.latency("07").countSkipped(1);
  reports.latency("07").countSkipped(2);
  const std::string text = reports.write("07");
  EXPECT_NE(text.find("skipped 2"), std::string::npos) << text;
  std::ifstream in(dir.path() / "r" / "sequence_07.json");
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j["timing"]["frames"], 1);  // latency and throughput: the processed scans only
  EXPECT_EQ(j["timing"]["skipped"], 2);
  EXPECT_EQ(j["timing"]["skipped_frames"], (std::vector<FrameIndex>{1, 2}));
}

TEST(SequenceReportsTest, TheStreamTimingPoolsEverySequenceSoFar) {
  testing::TempDir dir;
  SequenceReports reports(LabelConfig::loadDefault(), metrics::MetricsOptions{}, "lidar", (dir.path() / "r").string());
  transport::Header h;
  h.sensor_stamp_ns = 1'000'000'000;
  for (const char* id : {"00", "07"}) {
    h.sequence = id;
    for (int f = 0; f < 3; ++f) reports.addTrace(id, h, 1'000'000'000 + (std::string(id) == "00" ? 100'000'000 : 300'000'000));
  }
  reports.countSkipped("07", 5);
  reports.countLate("00");
  reports.write("00");
  reports.write("07");
  std::ifstream in(dir.path() / "r" / "stream.json");
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j["sequences"], (std::vector<std::string>{"00", "07"}));
  EXPECT_EQ(j["timing"]["frames"], 6);
  EXPECT_EQ(j["timing"]["skipped_frames"], (std::vector<FrameIndex>{5}));
  EXPECT_EQ(j["timing"]["feedback_late"], 1);
  // Three scans at 100 ms and three at 300 ms: the stream's p99 is 07's, its p50 between them.
  EXPECT_NEAR(j["timing"]["end_to_end_ms_p99"].get<double>(), 300.0, 10.0);
  std::ifstream seq(dir.path() / "r" / "sequence_00.json");
  EXPECT_EQ(nlohmann::json::parse(seq)["timing"]["frames"], 3);  // a sequence's own stay its own
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "r" / "stream.txt"));
}

TEST(SequenceReportsTest, AReportFolderThatCannotBeMadeIsAnErrorNotACrash) {
  testing::TempDir dir;
  std::ofstream(dir.path() / "file") << "x";
  SequenceReports reports(LabelConfig::loadDefault(), metrics::MetricsOptions{}, "lidar",
                          (dir.path() / "file" / "reports").string());
  try {
    reports.write("07");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kIo);
    EXPECT_NE(std::string(e.what()).find("sequence_07.json"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace pls4d::metrics_sink
