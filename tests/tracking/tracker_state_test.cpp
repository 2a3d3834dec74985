// A tracker restored from saveState() continues exactly as the one that saved it: the same
// ids for the same objects and new ids above every id issued (a restarted tracker service).
#include <gtest/gtest.h>

#include "moving_scene.hpp"
#include "pls4d/core/error.hpp"
#include "pls4d/tracking/tracker_interface.hpp"

namespace pls4d::tracking {
namespace {

std::vector<test::Scan> scene() {
  std::vector<test::MovingObject> objects(4);
  objects[0].start = {-50, -20, 0}, objects[0].velocity = {1.0f, 0, 0};
  objects[1].start = {-50, -5, 0}, objects[1].velocity = {0.8f, 0, 0};
  objects[2].start = {50, 10, 0}, objects[2].velocity = {-1.2f, 0, 0}, objects[2].first = 25;  // born late
  objects[3].start = {-30, 40, 0}, objects[3].velocity = {0.7f, 0, 0}, objects[3].hidden = {{12, 30}};
  std::vector<test::Scan> scans;
  for (int f = 0; f < 40; ++f) scans.push_back(test::makeScan(objects, f, 150, 5));
  return scans;
}

void expectRestoredTrackerContinuesExactly(TrackerKind kind, double centroid_gate_m = 0.0, double past_share = 0.4) {
  TrackerOptions o;
  o.tracker = kind;
  o.association.centroid_gate_m = centroid_gate_m;
  const auto labels = LabelConfig::loadDefault();
  const auto scans = scene();
  auto straight = CreateTracker(o, labels);
  auto before = CreateTracker(o, labels);
  std::unique_ptr<TrackerInterface> after;
  for (int f = 0; f < 40; ++f) {
    const auto v = test::makeVolume(scans, f, 4, past_share, 5);
    const auto input = v.input("00", static_cast<FrameIndex>(f));
    const auto expected = straight->track(input);
    if (f == 20) {  // the service dies here and restarts from the state it saved
      after = CreateTracker(o, labels);
      after->restoreState(before->saveState());
      EXPECT_EQ(after->saveState(), before->saveState());
      before.reset();
    }
    const auto got = (after ? after : before)->track(input);
    ASSERT_EQ(got.track_id, expected.track_id) << "frame " << f;
    ASSERT_EQ(got.label, expected.label) << "frame " << f;
  }
}

TEST(TrackerStateTest, ARestoredAssociationTrackerContinuesExactly) {
  expectRestoredTrackerContinuesExactly(TrackerKind::kAssociation);
}

// The centroids are state too: with no past points in the volumes only they carry the ids.
TEST(TrackerStateTest, ARestoredAssociationTrackerWithItsCentroidsContinuesExactly) {
  expectRestoredTrackerContinuesExactly(TrackerKind::kAssociation, 3.0, 0.0);
}

TEST(TrackerStateTest, ARestoredKalmanTrackerContinuesExactly) { expectRestoredTrackerContinuesExactly(TrackerKind::kKalman); }

TEST(TrackerStateTest, AStateOfAnotherKindOrBrokenIsAFormatError) {
  const auto labels = LabelConfig::loadDefault();
  TrackerOptions a, k;
  a.tracker = TrackerKind::kAssociation;
  k.tracker = TrackerKind::kKalman;
  auto association = CreateTracker(a, labels);
  auto kalman = CreateTracker(k, labels);
  const auto expectFormatError = [](TrackerInterface& t, const std::string& state) {
    try {
      t.restoreState(state);
      ADD_FAILURE() << "accepted " << state.size() << " bytes";
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::kFormat);
      EXPECT_EQ(e.where(), "tracker state");
    }
  };
  expectFormatError(*association, kalman->saveState());
  expectFormatError(*kalman, association->saveState());
  const std::string good = association->saveState();
  for (std::size_t n = 0; n < good.size(); ++n) expectFormatError(*association, good.substr(0, n));
  expectFormatError(*association, good + "x");
}

}  // namespace
}  // namespace pls4d::tracking
