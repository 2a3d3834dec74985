#include "pls4d/pipeline/volume_stage.hpp"

#include <gtest/gtest.h>

namespace pls4d::pipeline {
namespace {

alignment::AlignedScan scan(FrameIndex frame, std::size_t n, const std::string& sequence = "00") {
  alignment::AlignedScan s;
  s.id = {sequence, frame};
  for (std::size_t i = 0; i < n; ++i) s.world_points.push_back(static_cast<float>(i) * 0.5f, 1.0f, 0.0f, 0.1f);
  s.sensor_z.assign(n, 0.0f);
  return s;
}

volume::ScanPredictions predictions(std::size_t n, float objectness) {
  volume::ScanPredictions p;
  p.objectness.assign(n, objectness);
  p.learning_class.assign(n, 1);
  return p;
}

volume::VolumeOptions options(int tau) {
  volume::VolumeOptions o;
  o.tau = tau;
  o.ratio = 0.5;
  return o;
}

}  // namespace

TEST(VolumeStageTest, PastScansJoinOnceTheirPredictionsArrive) {
  VolumeStage stage(options(3));
  auto v0 = stage.build(scan(0, 100));
  EXPECT_EQ(v0.frames.size(), 1u);
  EXPECT_EQ(v0.size(), 100u);
  stage.setPredictions({"00", 0}, predictions(100, 1.0f));
  auto v1 = stage.build(scan(1, 100));
  ASSERT_EQ(v1.frames.size(), 2u);
  EXPECT_EQ(v1.frames[1], 0u);
  EXPECT_GT(v1.size(), 100u);
  stage.setPredictions({"00", 1}, predictions(100, 1.0f));
  auto v2 = stage.build(scan(2, 100));
  EXPECT_EQ(v2.frames, (std::vector<FrameIndex>{2, 1, 0}));
  // tau = 3: frame 0 leaves the window at frame 3.
  stage.setPredictions({"00", 2}, predictions(100, 1.0f));
  auto v3 = stage.build(scan(3, 100));
  EXPECT_EQ(v3.frames, (std::vector<FrameIndex>{3, 2, 1}));
}

TEST(VolumeStageTest, LatePredictionCutsTheWindowInsteadOfStalling) {
  VolumeStage stage(options(4));
  stage.build(scan(0, 50));
  stage.setPredictions({"00", 0}, predictions(50, 0.5f));
  stage.build(scan(1, 50));
  // Frame 1's predictions are late: frame 2's volume holds only the current scan, and frame 0
  // (behind the late one) is not used either.
  auto v2 = stage.build(scan(2, 50));
  EXPECT_EQ(v2.frames, (std::vector<FrameIndex>{2}));
  stage.setPredictions({"00", 1}, predictions(50, 0.5f));
  stage.setPredictions({"00", 2}, predictions(50, 0.5f));
  auto v3 = stage.build(scan(3, 50));
  EXPECT_EQ(v3.frames, (std::vector<FrameIndex>{3, 2, 1, 0}));
}

TEST(VolumeStageTest, NewSequenceOrFrameGapClearsTheWindow) {
  VolumeStage stage(options(4));
  stage.build(scan(0, 20));
  stage.setPredictions({"00", 0}, predictions(20, 0.5f));
  auto other = stage.build(scan(1, 20, "01"));
  EXPECT_EQ(other.frames.size(), 1u);
  stage.setPredictions({"01", 1}, predictions(20, 0.5f));
  auto gap = stage.build(scan(5, 20, "01"));
  EXPECT_EQ(gap.frames.size(), 1u);
}

}  // namespace pls4d::pipeline

namespace pls4d::pipeline {
namespace {

// A restarted sampler rebuilds its window from the scans it had sent volumes for, and is sent
// their predictions again in any order: predictions before their scan are kept until it comes.
TEST(VolumeStageTest, ARememberedWindowTakesPredictionsThatCameFirst) {
  VolumeStage stage(options(4));
  stage.setPredictions({"00", 5}, predictions(30, 0.5f));  // before any scan
  stage.setPredictions({"00", 6}, predictions(30, 0.5f));
  EXPECT_TRUE(stage.hasPredictions({"00", 5}));
  stage.remember(scan(4, 30));
  stage.setPredictions({"00", 4}, predictions(30, 0.5f));
  stage.remember(scan(5, 30));
  stage.remember(scan(6, 30));
  EXPECT_TRUE(stage.hasPredictions({"00", 6}));
  EXPECT_FALSE(stage.hasPredictions({"00", 7}));
  const auto v = stage.build(scan(7, 30));
  EXPECT_EQ(v.frames, (std::vector<FrameIndex>{7, 6, 5, 4}));
}

}  // namespace
}  // namespace pls4d::pipeline
