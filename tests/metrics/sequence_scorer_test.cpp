// The metrics sink's pairing of ground truth with predictions.
#include <gtest/gtest.h>

#include "frame_builder.hpp"
#include "pls4d/core/error.hpp"
#include "pls4d/metrics/sequence_scorer.hpp"

namespace pls4d::metrics::testing {
namespace {

TEST(SequenceScorerTest, AFrameIsScoredOnceBothHalvesAreInWhicheverComesFirst) {
  SequenceScorer scorer(LabelConfig::loadDefault(), MetricsOptions{}, "07");
  FrameBuilder f;
  f.same(100, kCar, 1).same(200, kRoad, 0);
  EXPECT_FALSE(scorer.addTruth(0, f.gt));
  EXPECT_EQ(scorer.waiting(), 1u);
  EXPECT_TRUE(scorer.addPrediction(0, f.pred));
  EXPECT_FALSE(scorer.addPrediction(1, f.pred));  // prediction first this time
  EXPECT_TRUE(scorer.addTruth(1, f.gt));
  EXPECT_EQ(scorer.waiting(), 0u);
  EXPECT_EQ(scorer.summary().frames, 2u);
}

TEST(SequenceScorerTest, ABadFrameIsDroppedAndSpoilsNoOther) {
  SequenceScorer scorer(LabelConfig::loadDefault(), MetricsOptions{}, "07");
  FrameBuilder good;
  good.same(100, kCar, 1).same(200, kRoad, 0);
  FrameBuilder bad = good;
  bad.gt[5] = 0xFFFF;  // a semantic id absent from learning_map
  scorer.addPrediction(1, bad.pred);
  try {
    scorer.addTruth(1, bad.gt);
    FAIL() << "an unknown label id was scored";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("frame 1"), std::string::npos) << e.what();
  }
  EXPECT_EQ(scorer.waiting(), 0u) << "the bad frame stays pending and would be retried";
  EXPECT_TRUE(scorer.addTruth(2, good.gt) || scorer.addPrediction(2, good.pred));
  EXPECT_EQ(scorer.summary().frames, 1u);
}

}  // namespace
}  // namespace pls4d::metrics::testing
