#include "pls4d/service/stage_service_options.hpp"

#include <fstream>

#include <gtest/gtest.h>

#include "pls4d/core/error.hpp"
#include "pls4d/core/paths.hpp"
#include "pls4d/testing/test_paths.hpp"

namespace pls4d::service {
namespace {

std::string writeYaml(const testing::TempDir& dir, const std::string& text) {
  const auto path = (dir.path() / "stage.yaml").string();
  std::ofstream(path) << text;
  return path;
}

const char* kValid = R"(stage_services:
  wait_for_readers_s: 2.5
  volume_sampler: {feedback_timeout_ms: 120}
  inference: {ground_truth_timeout_ms: 900}
  metrics_sink: {lost_frame_timeout_ms: 700}
)";

TEST(StageServiceOptionsTest, LoadsTheShippedFile) {
  const auto o = loadStageServiceOptions(configPath("stage_services.yaml"));
  EXPECT_GT(o.feedback_timeout_ms, 0);
  EXPECT_GT(o.wait_for_readers_s, 0.0);
}

TEST(StageServiceOptionsTest, ReadsEveryField) {
  testing::TempDir dir;
  const auto o = loadStageServiceOptions(writeYaml(dir, kValid));
  EXPECT_DOUBLE_EQ(o.wait_for_readers_s, 2.5);
  EXPECT_EQ(o.feedback_timeout_ms, 120);
  EXPECT_EQ(o.ground_truth_timeout_ms, 900);
  EXPECT_EQ(o.lost_frame_timeout_ms, 700);
  EXPECT_FALSE(o.inference_release_heap);  // optional, off: LibTorch's allocations stay glibc's
}


void expectConfigError(const std::string& text, const std::string& field) {
  testing::TempDir dir;
  try {
    loadStageServiceOptions(writeYaml(dir, text));
    FAIL() << "no error for " << field;
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kConfig);
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
  }
}

TEST(StageServiceOptionsTest, RejectsBadFilesNamingTheField) {
  std::string text = kValid;
  expectConfigError(text + "  extra: 1\n", "stage_services.extra");
  expectConfigError(std::string(kValid).replace(std::string(kValid).find("120"), 3, "-5"), "feedback_timeout_ms");
  expectConfigError(std::string(kValid).replace(std::string(kValid).find("2.5"), 3, "abc"), "wait_for_readers_s");
  expectConfigError("stage_services:\n  wait_for_readers_s: 1\n  inference: {ground_truth_timeout_ms: 1}\n",
                    "volume_sampler");
  expectConfigError("other: 1\n", "stage_services");
  expectConfigError("stage_services: [1\n", "YAML");
  expectConfigError(text + "  wait_for_readers_s: 3\n", "wait_for_readers_s");  // duplicate key
  expectConfigError(std::string(kValid).replace(std::string(kValid).find("700"), 3, "0"), "lost_frame_timeout_ms");
}

TEST(StageServiceOptionsTest, InferenceMayFollowTheCommonHeapPolicy) {
  testing::TempDir dir;
  std::string text = kValid;
  text.replace(text.find("ground_truth_timeout_ms: 900"), 28, "ground_truth_timeout_ms: 900, release_heap: true");
  EXPECT_TRUE(loadStageServiceOptions(writeYaml(dir, text)).inference_release_heap);
  text.replace(text.find("release_heap: true"), 18, "release_heap: maybe");
  expectConfigError(text, "stage_services.inference.release_heap");
}

TEST(StageServiceOptionsTest, TheNetworkThreadsOfTheServiceAreItsOwnOrThePipelines) {
  testing::TempDir dir;
  std::string text = kValid;
  EXPECT_EQ(loadStageServiceOptions(writeYaml(dir, text)).inference_threads, 0);  // optional: pipeline.yaml's
  text.replace(text.find("ground_truth_timeout_ms: 900"), 28, "ground_truth_timeout_ms: 900, threads: 1");
  EXPECT_EQ(loadStageServiceOptions(writeYaml(dir, text)).inference_threads, 1);
  text.replace(text.find("threads: 1"), 10, "threads: -2");
  expectConfigError(text, "stage_services.inference.threads");
}

TEST(StageServiceOptionsTest, TheSamplerSkipsOnlyWhenAskedTo) {
  testing::TempDir dir;
  EXPECT_EQ(loadStageServiceOptions(writeYaml(dir, kValid)).max_backlog, 0);  // optional: never skip
  EXPECT_EQ(loadStageServiceOptions(configPath("stage_services.yaml")).max_backlog, 0);  // shipped: replays
  std::string text = kValid;
  text.replace(text.find("feedback_timeout_ms: 120"), 24, "feedback_timeout_ms: 120, max_backlog: 2");
  EXPECT_EQ(loadStageServiceOptions(writeYaml(dir, text)).max_backlog, 2);
  text.replace(text.find("max_backlog: 2"), 14, "max_backlog: -1");
  expectConfigError(text, "stage_services.volume_sampler.max_backlog");
}

TEST(StageServiceOptionsTest, AFrameThatSkipsAheadWaitsForTheOnesBeforeItAsConfigured) {
  testing::TempDir dir;
  EXPECT_EQ(loadStageServiceOptions(writeYaml(dir, kValid)).frame_gap_timeout_ms, 500);  // optional
  std::string text = kValid;
  text.replace(text.find("wait_for_readers_s: 2.5"), 23, "wait_for_readers_s: 2.5\n  frame_gap_timeout_ms: 80");
  EXPECT_EQ(loadStageServiceOptions(writeYaml(dir, text)).frame_gap_timeout_ms, 80);
  text.replace(text.find("frame_gap_timeout_ms: 80"), 24, "frame_gap_timeout_ms: -1");
  expectConfigError(text, "stage_services.frame_gap_timeout_ms");
}

TEST(StageServiceOptionsTest, MissingFileIsAnIoError) {
  try {
    loadStageServiceOptions("/nonexistent/stage.yaml");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kIo);
  }
}

}  // namespace
}  // namespace pls4d::service
