#include "pls4d/pipeline/volume_stage.hpp"

#include <algorithm>

#include <gtest/gtest.h>

namespace pls4d::pipeline {
namespace {

alignment::AlignedScan scan(FrameIndex frame, std::size_t n, const std::string& sequence = "00") {
  alignment::AlignedScan s;
  s.id = {sequence, frame};
  for (std::size_t i = 0; i < n; ++i) s.world_points.push_back(static_cast<float>(i) * 0.5f, 1.0f, 0.0f, 0.1f);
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
  o.strategy = volume::Strategy::kImportance;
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

TEST(VolumeStageTest, ALatePredictionKeepsTheWindowWithStandIns) {
  VolumeStage stage(options(4));
  stage.build(scan(0, 50));
  stage.setPredictions({"00", 0}, predictions(50, 0.5f));
  stage.build(scan(1, 50));
  EXPECT_EQ(stage.lastStandIns(), 0u);
  // Frame 1's predictions are late: frame 2's volume still holds frames 1 and 0, frame 1
  // sampled by stand-ins (frame 0's predictions at its nearest points).
  auto v2 = stage.build(scan(2, 50));
  EXPECT_EQ(v2.frames, (std::vector<FrameIndex>{2, 1, 0}));
  EXPECT_EQ(stage.lastStandIns(), 1u);
  stage.setPredictions({"00", 1}, predictions(50, 0.5f));
  stage.setPredictions({"00", 2}, predictions(50, 0.5f));
  auto v3 = stage.build(scan(3, 50));
  EXPECT_EQ(v3.frames, (std::vector<FrameIndex>{3, 2, 1, 0}));
  EXPECT_EQ(stage.lastStandIns(), 0u);
}

// Nothing fed back at all: the window still fills (uniform stand-ins), never 0 past scans.
TEST(VolumeStageTest, NoPastScanIsLeftOutWhileNoPredictionArrives) {
  for (const auto fallback : {volume::MissingPredictions::kNearest, volume::MissingPredictions::kUniform}) {
    auto o = options(4);
    o.missing_predictions = fallback;
    VolumeStage stage(o);
    for (FrameIndex f = 0; f < 5; ++f) {
      const auto v = stage.build(scan(f, 40));
      EXPECT_EQ(v.frames.size(), std::min<std::size_t>(f + 1, 4)) << "frame " << f;
      EXPECT_EQ(stage.lastStandIns(), std::min<std::size_t>(f, 3));
      EXPECT_GT(v.size(), 40u * (f > 0)) << "frame " << f << ": no past point sampled";
    }
  }
}

// The nearest stand-in samples where the known scan saw objects: points near frame 0's high
// objectness are drawn far more often into the volume than with uniform stand-ins.
TEST(VolumeStageTest, NearestStandInsFollowTheKnownObjectness) {
  constexpr std::size_t kPoints = 4000, kObject = 400;  // a 40 m x 25 m grid; the object: its first 5 rows
  auto grid = [](FrameIndex frame) {
    alignment::AlignedScan s;
    s.id = {"00", frame};
    for (std::size_t i = 0; i < kPoints; ++i)
      s.world_points.push_back(static_cast<float>(i % 80) * 0.5f, static_cast<float>(i / 80) * 0.5f, 0.0f, 0.1f);
    return s;
  };
  auto drawnFromObject = [&](volume::MissingPredictions fallback) {
    auto o = options(3);
    o.ratio = 0.1;
    o.missing_predictions = fallback;
    VolumeStage stage(o);
    stage.build(grid(0));
    auto p = predictions(kPoints, 0.0f);
    std::fill(p.objectness.begin(), p.objectness.begin() + kObject, 1.0f);
    stage.setPredictions({"00", 0}, p);
    stage.build(grid(1));  // frame 1's predictions never come
    const auto v = stage.build(grid(2));
    std::size_t drawn = 0, on_object = 0;
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (v.source_frame[i] != 1) continue;
      ++drawn;
      on_object += v.source_index[i] < kObject;
    }
    EXPECT_GT(drawn, 0u);
    return drawn ? static_cast<double>(on_object) / static_cast<double>(drawn) : 0.0;
  };
  // Weights objectness + offset: 1.1 on the object, 0.1 elsewhere, so about 55% of the draws
  // (nearest) against the object's 10% share of the scan (uniform).
  const double nearest = drawnFromObject(volume::MissingPredictions::kNearest);
  const double uniform = drawnFromObject(volume::MissingPredictions::kUniform);
  EXPECT_GT(nearest, 0.4);
  EXPECT_LT(uniform, 0.2);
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

// A restarted ego_align resends its last scans (transient local); the sampler, which was not
// restarted, holds them already. Remembering them again used to clear the window, since a frame
// before the front does not follow it, and with it predictions that are never sent again.
TEST(VolumeStageTest, ScansSentAgainKeepTheWindowAndItsPredictions) {
  VolumeStage stage(options(4));
  for (FrameIndex f = 10; f <= 13; ++f) {
    stage.build(scan(f, 30));
    stage.setPredictions({"00", f}, predictions(30, 0.5f));
  }
  for (FrameIndex f = 9; f <= 13; ++f) stage.remember(scan(f, 30));  // resent, oldest first
  for (FrameIndex f = 10; f <= 13; ++f) EXPECT_TRUE(stage.hasPredictions({"00", f})) << f;
  const auto v = stage.build(scan(14, 30));
  EXPECT_EQ(v.frames, (std::vector<FrameIndex>{14, 13, 12, 11}));
  EXPECT_EQ(stage.lastStandIns(), 0u);
  stage.remember(scan(0, 30, "01"));  // another sequence still starts a window of its own
  EXPECT_FALSE(stage.hasPredictions({"00", 13}));
}

}  // namespace
}  // namespace pls4d::pipeline

namespace pls4d::pipeline {
namespace {

// Predictions whose objectness varies along the scan, so that which points are drawn matters.
volume::ScanPredictions rampPredictions(std::size_t n, std::size_t frame) {
  volume::ScanPredictions p;
  for (std::size_t i = 0; i < n; ++i) {
    p.objectness.push_back(static_cast<float>((i * 7 + frame * 13) % 100) / 100.0f);
    p.learning_class.push_back(i % 3 == 0 ? 1 : 9);
  }
  return p;
}

// The streaming sampler's two steps (place while the newest past scan's predictions are on
// their way, buildPlaced once they are in) give the volumes of build() in one go.
TEST(VolumeStageTest, APlacedScanGivesTheVolumeBuiltInOneGo) {
  VolumeStage whole(options(4)), placed(options(4));
  for (FrameIndex f = 0; f < 7; ++f) {
    const volume::Volume expected = whole.build(scan(f, 300));
    placed.place(scan(f, 300));
    // From frame 1 on only the newest past scan (f - 1) lacks predictions: the rest is drawn.
    EXPECT_EQ(placed.prepared(), f >= 1) << "frame " << f;
    if (f >= 1) placed.setPredictions({"00", f - 1}, rampPredictions(300, f - 1));
    const volume::Volume got = placed.buildPlaced();
    EXPECT_EQ(got.frames, expected.frames) << "frame " << f;
    EXPECT_EQ(got.source_index, expected.source_index) << "frame " << f;
    EXPECT_EQ(got.xyz, expected.xyz) << "frame " << f;
    EXPECT_EQ(placed.lastStandIns(), 0u);
    whole.setPredictions({"00", f}, rampPredictions(300, f));  // `placed` gets them after its next place()
  }
}

// Predictions of an older past scan sent again (an upstream restart) replace what was drawn from.
TEST(VolumeStageTest, ReplacedOlderPredictionsAreNotDrawnFromTheOldOnes) {
  VolumeStage stage(options(4)), reference(options(4));
  for (FrameIndex f = 0; f < 3; ++f) {
    for (VolumeStage* s : {&stage, &reference}) {
      s->build(scan(f, 300));
      s->setPredictions({"00", f}, rampPredictions(300, f < 2 ? f : 9));  // frame 2's come later
    }
  }
  reference.setPredictions({"00", 1}, rampPredictions(300, 7));
  reference.setPredictions({"00", 2}, rampPredictions(300, 2));
  stage.place(scan(3, 300));
  ASSERT_FALSE(stage.prepared());  // frame 2 (offset 1) already has predictions: nothing to wait for
  VolumeStage waiting(options(4));
  for (FrameIndex f = 0; f < 3; ++f) {
    waiting.build(scan(f, 300));
    if (f < 2) waiting.setPredictions({"00", f}, rampPredictions(300, f));
  }
  waiting.place(scan(3, 300));
  ASSERT_TRUE(waiting.prepared());
  waiting.setPredictions({"00", 1}, rampPredictions(300, 7));  // offset 2, replaced
  EXPECT_FALSE(waiting.prepared());
  waiting.setPredictions({"00", 2}, rampPredictions(300, 2));
  EXPECT_EQ(waiting.buildPlaced().source_index, reference.build(scan(3, 300)).source_index);
}

// A late newest past scan is sampled by stand-ins; what was drawn for the older ones stands.
TEST(VolumeStageTest, APlacedScanWhosePredictionsStayLateTakesStandIns) {
  VolumeStage stage(options(4));
  for (FrameIndex f = 0; f < 3; ++f) {
    stage.build(scan(f, 200));
    stage.setPredictions({"00", f}, rampPredictions(200, f));
  }
  stage.build(scan(3, 200));  // frame 3's predictions never come
  stage.place(scan(4, 200));
  EXPECT_TRUE(stage.prepared());
  const volume::Volume v = stage.buildPlaced();
  EXPECT_EQ(v.frames, (std::vector<FrameIndex>{4, 3, 2, 1}));
  EXPECT_EQ(stage.lastStandIns(), 1u);
}

}  // namespace
}  // namespace pls4d::pipeline
