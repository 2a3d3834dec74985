#include <cmath>

#include <gtest/gtest.h>

#include "frame_builder.hpp"
#include "pls4d/metrics/evaluator.hpp"

namespace pls4d::metrics {
namespace {

using namespace testing;

Evaluator allMetrics() { return Evaluator(LabelConfig::loadDefault()); }

TEST(PanopticQualityTest, PerfectPredictionScoresOneOnPresentClasses) {
  auto ev = allMetrics();
  const auto f = FrameBuilder().same(100, kCar, 1).same(80, kCar, 2).same(300, kRoad, 0);
  ev.addFrame("08", f.gt, f.pred);
  const auto p = *ev.summary().panoptic;
  EXPECT_DOUBLE_EQ(p.pq_per_class[1], 1.0);
  EXPECT_DOUBLE_EQ(p.pq_per_class[9], 1.0);
  EXPECT_EQ(p.tp[1], 2u);
  EXPECT_DOUBLE_EQ(p.pq, 2.0 / 19.0);  // absent classes count as 0 in the 19-class mean
  EXPECT_DOUBLE_EQ(p.miou, 2.0 / 19.0);
}

TEST(PanopticQualityTest, MatchesAboveHalfIoUAndCountsLargeMisses) {
  // Car 1: 100 points, 60 predicted as id 5 (IoU 0.6, TP); car 2: 100 points, predicted id 6
  // on 40 of them plus 30 road points (IoU 40/130, no match: FN and FP, both >= 50 points).
  auto ev = allMetrics();
  const auto f = FrameBuilder()
                     .add(60, kCar, 1, kCar, 5)
                     .add(40, kCar, 1, kRoad, 0)
                     .add(40, kCar, 2, kCar, 6)
                     .add(60, kCar, 2, kRoad, 0)
                     .add(30, kRoad, 0, kCar, 6)
                     .same(400, kRoad, 0);
  ev.addFrame("08", f.gt, f.pred);
  const auto p = *ev.summary().panoptic;
  EXPECT_EQ(p.tp[1], 1u);
  EXPECT_EQ(p.fn[1], 1u);
  EXPECT_EQ(p.fp[1], 1u);
  EXPECT_DOUBLE_EQ(p.sq_per_class[1], 0.6);
  EXPECT_DOUBLE_EQ(p.rq_per_class[1], 1.0 / (1.0 + 0.5 + 0.5));
  EXPECT_DOUBLE_EQ(p.pq_per_class[1], 0.6 * 0.5);
}

TEST(PanopticQualityTest, SmallUnmatchedSegmentsAreNeitherFalsePositiveNorNegative) {
  auto ev = allMetrics();
  const auto f = FrameBuilder().add(49, kCar, 1, kRoad, 0).add(49, kRoad, 0, kCar, 9).same(300, kRoad, 0);
  ev.addFrame("08", f.gt, f.pred);
  const auto p = *ev.summary().panoptic;
  EXPECT_EQ(p.fn[1], 0u);
  EXPECT_EQ(p.fp[1], 0u);
}

TEST(MotsTest, IdSwitchIsCountedAgainstTheLastMatchedTrack) {
  // Four frames of one car: predicted id 21, 21, (missed), 22: one switch, TP 3, FN 1.
  auto ev = allMetrics();
  for (int t = 0; t < 4; ++t) {
    auto f = FrameBuilder().same(300, kRoad, 0);
    if (t == 2) f.add(100, kCar, 1, kRoad, 0);
    else f.add(100, kCar, 1, kCar, t < 2 ? 21 : 22);
    ev.addFrame("08", f.gt, f.pred);
  }
  const auto m = *ev.summary().mots;
  EXPECT_EQ(m.tp[1], 3u);
  EXPECT_EQ(m.fn[1], 1u);
  EXPECT_EQ(m.ids[1], 1u);
  EXPECT_DOUBLE_EQ(m.motsa_per_class[1], (3.0 - 0.0 - 1.0) / (3.0 + 1.0 + 1e-8));
  EXPECT_DOUBLE_EQ(m.soft_ids[1], 1.0);
  EXPECT_DOUBLE_EQ(m.ptq_per_class[1], (3.0 - 1.0) / (3.0 + 0.5));
}

TEST(MotsTest, MotsaGoesNegativeWhileLstqStaysMeaningful) {
  // The paper's argument (Sec. 3): one well-tracked car and three false-positive cars on road.
  // MOTSA = (TP - FP - IDS) / |GT| = (2 - 6) / 2 < 0, LSTQ stays in [0, 1] and still credits
  // the tracked car.
  auto ev = allMetrics();
  for (int t = 0; t < 2; ++t) {
    auto f = FrameBuilder().add(100, kCar, 1, kCar, 21).same(300, kRoad, 0);
    for (std::uint32_t k = 0; k < 3; ++k) f.add(60, kRoad, 0, kCar, 30 + k);
    ev.addFrame("08", f.gt, f.pred);
  }
  const auto s = ev.summary();
  EXPECT_EQ(s.mots->fp[1], 6u);
  EXPECT_DOUBLE_EQ(s.mots->motsa_per_class[1], (2.0 - 6.0) / (2.0 + 1e-8));
  EXPECT_LT(s.mots->motsa_per_class[1], 0.0);
  EXPECT_DOUBLE_EQ(s.lstq->s_assoc, 200.0 / 200.0 * (200.0 / 200.0));
  EXPECT_GT(s.lstq->lstq, 0.5);
  EXPECT_LE(s.lstq->lstq, 1.0);
}

TEST(MotsTest, PredictionsMostlyOnVoidAreNoFalsePositives) {
  auto ev = allMetrics();
  const auto f = FrameBuilder().same(100, kCar, 1).add(60, kUnlabelled, 0, kCar, 40).same(200, kRoad, 0);
  ev.addFrame("08", f.gt, f.pred);
  EXPECT_EQ(ev.summary().mots->fp[1], 0u);
}

TEST(MotsTest, SmallPredictedIdsAreNotInstances) {
  // Predicted ids below 20 are "no instance": the car is missed (FN), nothing is an FP.
  auto ev = allMetrics();
  const auto f = FrameBuilder().add(100, kCar, 1, kCar, 3).same(200, kRoad, 0);
  ev.addFrame("08", f.gt, f.pred);
  const auto m = *ev.summary().mots;
  EXPECT_EQ(m.tp[1], 0u);
  EXPECT_EQ(m.fn[1], 1u);
}

TEST(MotsTest, EmptyPredictionMissesEverything) {
  auto ev = allMetrics();
  const auto f = FrameBuilder().add(100, kCar, 1, kUnlabelled, 0).add(200, kRoad, 0, kUnlabelled, 0);
  ev.addFrame("08", f.gt, f.pred);
  const auto s = ev.summary();
  EXPECT_EQ(s.mots->fn[1], 1u);
  EXPECT_EQ(s.mots->fn[9], 1u);
  EXPECT_DOUBLE_EQ(s.mots->motsa_per_class[1], 0.0);
  EXPECT_DOUBLE_EQ(s.panoptic->pq, 0.0);
}

}  // namespace
}  // namespace pls4d::metrics
