#include <cmath>

#include <gtest/gtest.h>

#include "frame_builder.hpp"
#include "pls4d/metrics/evaluator.hpp"

namespace pls4d::metrics {
namespace {

using namespace testing;

Evaluator lstqEvaluator(std::uint32_t min_inst_points) {
  MetricsOptions o;
  o.min_inst_points = min_inst_points;
  return Evaluator(LabelConfig::loadDefault(), o, MetricSet{true, false, false});
}

LstqResult lstqOf(const Evaluator& ev) { return *ev.summary().lstq; }

TEST(LstqTest, PerfectPredictionScoresOneWithMinInstPointsZero) {
  auto ev = lstqEvaluator(0);
  for (int t = 0; t < 3; ++t) ev.addFrame("08", FrameBuilder().same(60, kCar, 1).same(70, kCar, 2).same(100, kRoad, 0).gt,
                                          FrameBuilder().same(60, kCar, 1).same(70, kCar, 2).same(100, kRoad, 0).pred);
  const auto r = lstqOf(ev);
  EXPECT_DOUBLE_EQ(r.s_assoc, 1.0);
  EXPECT_DOUBLE_EQ(r.s_cls, 1.0);
  EXPECT_DOUBLE_EQ(r.lstq, 1.0);
  EXPECT_EQ(r.tubes_per_class[1], 2u);
}

TEST(LstqTest, IdSwitchInTheMiddleOfATubeHalvesAssociation) {
  // |g| = 400, two predicted tubes of 200 points inside it: IoU 1/2 each, so
  // S_assoc = (1/400) (200 * 1/2 + 200 * 1/2) = 1/2.
  auto ev = lstqEvaluator(0);
  for (int t = 0; t < 4; ++t) {
    const auto f = FrameBuilder().add(100, kCar, 1, kCar, t < 2 ? 1 : 2).same(100, kRoad, 0);
    ev.addFrame("08", f.gt, f.pred);
  }
  const auto r = lstqOf(ev);
  EXPECT_DOUBLE_EQ(r.s_assoc, 0.5);
  EXPECT_DOUBLE_EQ(r.s_cls, 1.0);
  EXPECT_DOUBLE_EQ(r.lstq, std::sqrt(0.5));
}

TEST(LstqTest, TwoObjectsMergedIntoOnePredictionScoreHalf) {
  // Each |g| = 200 inside |p| = 400: IoU 1/2, S_assoc = (1/200) * 200 * 1/2 = 1/2 per tube.
  auto ev = lstqEvaluator(0);
  for (int t = 0; t < 2; ++t) {
    const auto f = FrameBuilder().add(100, kCar, 1, kCar, 5).add(100, kCar, 2, kCar, 5);
    ev.addFrame("08", f.gt, f.pred);
  }
  EXPECT_DOUBLE_EQ(lstqOf(ev).s_assoc, 0.5);
}

TEST(LstqTest, OneObjectSplitInTwoScoresHalf) {
  auto ev = lstqEvaluator(0);
  for (int t = 0; t < 2; ++t) {
    const auto f = FrameBuilder().add(100, kCar, 1, kCar, 3).add(100, kCar, 1, kCar, 4);
    ev.addFrame("08", f.gt, f.pred);
  }
  EXPECT_DOUBLE_EQ(lstqOf(ev).s_assoc, 0.5);
}

TEST(LstqTest, ClassConfusionWithPerfectTrackingLeavesAssociationUnchanged) {
  auto right = lstqEvaluator(0), confused = lstqEvaluator(0);
  for (int t = 0; t < 3; ++t) {
    const auto a = FrameBuilder().add(80, kTruck, 4, kTruck, 9).add(50, kTruck, 6, kTruck, 8).same(200, kRoad, 0);
    const auto b =
        FrameBuilder().add(80, kTruck, 4, kOtherVehicle, 9).add(50, kTruck, 6, kOtherVehicle, 8).same(200, kRoad, 0);
    right.addFrame("08", a.gt, a.pred);
    confused.addFrame("08", b.gt, b.pred);
  }
  const auto r = lstqOf(right), c = lstqOf(confused);
  EXPECT_DOUBLE_EQ(c.s_assoc, r.s_assoc);
  EXPECT_DOUBLE_EQ(c.s_assoc, 1.0);
  // truck (IoU 0, all FN), other-vehicle (IoU 0, all FP) and road (1) have non-zero unions.
  EXPECT_DOUBLE_EQ(c.s_cls, 1.0 / 3.0);
  EXPECT_LT(c.lstq, r.lstq);
}

TEST(LstqTest, EmptyPredictionScoresZero) {
  auto ev = lstqEvaluator(50);
  const auto f = FrameBuilder().add(100, kCar, 1, kUnlabelled, 0).add(300, kRoad, 0, kUnlabelled, 0);
  ev.addFrame("08", f.gt, f.pred);
  const auto r = lstqOf(ev);
  EXPECT_DOUBLE_EQ(r.s_assoc, 0.0);
  EXPECT_DOUBLE_EQ(r.s_cls, 0.0);  // class 0 now has a union: it is counted, with IoU 0
  EXPECT_DOUBLE_EQ(r.lstq, 0.0);
}

TEST(LstqTest, FramesWithoutThingsDoNotBreakATube) {
  auto ev = lstqEvaluator(0);
  for (int t = 0; t < 3; ++t) {
    auto f = FrameBuilder().same(100, kRoad, 0);
    if (t != 1) f.same(60, kCar, 3);
    ev.addFrame("08", f.gt, f.pred);
  }
  const auto r = lstqOf(ev);
  EXPECT_EQ(r.tubes_per_class[1], 1u);
  EXPECT_DOUBLE_EQ(r.s_assoc, 1.0);
}

TEST(LstqTest, NoGroundTruthThingsLeaveAssociationUndefined) {
  auto ev = lstqEvaluator(50);
  const auto f = FrameBuilder().same(100, kRoad, 0).add(60, kBuilding, 0, kCar, 30);
  ev.addFrame("08", f.gt, f.pred);
  EXPECT_TRUE(std::isnan(lstqOf(ev).s_assoc));  // 0 / 0 tubes, as the reference (numpy) gives
}

TEST(LstqTest, IdsReusedInAnotherSequenceAreOtherObjects) {
  // The same ground-truth id in two sequences is two tubes; a new predicted id for the second
  // is no switch. In one sequence it would be: S_assoc 1/2.
  auto two = lstqEvaluator(0), one = lstqEvaluator(0);
  const auto a = FrameBuilder().add(100, kCar, 1, kCar, 7), b = FrameBuilder().add(100, kCar, 1, kCar, 8);
  two.addFrame("00", a.gt, a.pred);
  two.addFrame("01", b.gt, b.pred);
  one.addFrame("00", a.gt, a.pred);
  one.addFrame("00", b.gt, b.pred);
  EXPECT_DOUBLE_EQ(lstqOf(two).s_assoc, 1.0);
  EXPECT_EQ(lstqOf(two).tubes_per_class[1], 2u);
  EXPECT_DOUBLE_EQ(lstqOf(one).s_assoc, 0.5);
}

TEST(LstqTest, SegmentsAtOrBelowMinInstPointsAreLeftOutOfTubes) {
  // Frame 1 holds 50 points of the object: not MORE than 50, so not in the tube, while the
  // prediction keeps them: |g| = 120, |p| = 170, IoU = 120/170, S_assoc = 120/170.
  auto ev = lstqEvaluator(50);
  const auto f0 = FrameBuilder().same(120, kCar, 1), f1 = FrameBuilder().same(50, kCar, 1);
  ev.addFrame("08", f0.gt, f0.pred);
  ev.addFrame("08", f1.gt, f1.pred);
  EXPECT_DOUBLE_EQ(lstqOf(ev).s_assoc, 120.0 / 170.0);
}

TEST(LstqTest, UnlabelledGroundTruthPointsAreIgnored) {
  auto ev = lstqEvaluator(0);
  const auto f = FrameBuilder().same(100, kCar, 1).add(500, kUnlabelled, 0, kCar, 1);
  ev.addFrame("08", f.gt, f.pred);
  const auto r = lstqOf(ev);
  EXPECT_DOUBLE_EQ(r.s_assoc, 1.0);
  EXPECT_DOUBLE_EQ(r.s_cls, 1.0);
}

TEST(LstqTest, PerClassAssociationAndIoU) {
  auto ev = lstqEvaluator(0);
  for (int t = 0; t < 2; ++t) {
    const auto f = FrameBuilder().same(100, kCar, 1).add(100, kPerson, 2, kPerson, t == 0 ? 2 : 3).add(100, kRoad, 0, kBuilding, 0);
    ev.addFrame("08", f.gt, f.pred);
  }
  const auto r = lstqOf(ev);
  EXPECT_DOUBLE_EQ(r.assoc_per_class[1], 1.0);
  EXPECT_DOUBLE_EQ(r.assoc_per_class[6], 0.5);
  EXPECT_DOUBLE_EQ(r.s_assoc, 0.75);
  EXPECT_DOUBLE_EQ(r.iou_per_class[9], 0.0);   // road all predicted building
  EXPECT_DOUBLE_EQ(r.iou_per_class[13], 0.0);
  EXPECT_DOUBLE_EQ(r.s_cls, 0.5);  // car 1, person 1, road 0, building 0
  EXPECT_DOUBLE_EQ(r.iou_things, 2.0 / 8.0);
}

}  // namespace
}  // namespace pls4d::metrics
