// The inference service's ground-truth buffer for the oracle backend.
#include <gtest/gtest.h>

#include "pls4d/core/error.hpp"
#include "pls4d/pipeline/ground_truth_buffer.hpp"

namespace pls4d::pipeline {
namespace {

// Three points: frame 5 index 1, frame 4 index 0, frame 5 index 0.
volume::Volume threePoints() {
  volume::Volume v;
  v.xyz.assign(9, 0.0f);
  v.t = {0, 1, 0};
  v.source_frame = {5, 4, 5};
  v.source_index = {1, 0, 0};
  return v;
}

TEST(GroundTruthBufferTest, FillsEachPointFromItsSourceFrameAndIndex) {
  GroundTruthBuffer gt;
  gt.add("07", 4, {40, 41});
  gt.add("07", 5, {50, 51});
  auto v = threePoints();
  ASSERT_TRUE(gt.fill("07", v));
  EXPECT_EQ(v.labels, (std::vector<std::uint32_t>{51, 40, 50}));
}

TEST(GroundTruthBufferTest, WaitsWhileASourceFrameIsMissing) {
  GroundTruthBuffer gt;
  gt.add("07", 5, {50, 51});
  auto v = threePoints();
  EXPECT_FALSE(gt.fill("07", v));
  EXPECT_TRUE(v.labels.empty());
  gt.add("07", 4, {40});
  EXPECT_TRUE(gt.fill("07", v));
}

TEST(GroundTruthBufferTest, AnotherSequencesLabelsNeverFillAVolume) {
  GroundTruthBuffer gt;
  gt.add("07", 4, {40});
  gt.add("07", 5, {50, 51});
  auto v = threePoints();
  EXPECT_FALSE(gt.fill("08", v));
  gt.add("08", 5, {1, 2});  // a new sequence forgets 07
  EXPECT_EQ(gt.frames(), 1u);
  EXPECT_FALSE(gt.fill("07", v));
}

TEST(GroundTruthBufferTest, TooFewLabelsIsAnErrorNamingTheFrame) {
  GroundTruthBuffer gt;
  gt.add("07", 4, {40});
  gt.add("07", 5, {50});  // index 1 is needed
  auto v = threePoints();
  try {
    gt.fill("07", v);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kMismatch);
    EXPECT_NE(std::string(e.what()).find("frame 5"), std::string::npos) << e.what();
  }
}

TEST(GroundTruthBufferTest, ForgetsFramesNoLaterVolumeUses) {
  GroundTruthBuffer gt;
  for (FrameIndex f = 0; f < 20; ++f) gt.add("07", f, {f});
  gt.forgetBefore(19, 16);  // keeps 3..19
  EXPECT_EQ(gt.frames(), 17u);
}

}  // namespace
}  // namespace pls4d::pipeline
