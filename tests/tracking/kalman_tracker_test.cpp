#include <set>

#include <gtest/gtest.h>

#include "moving_scene.hpp"
#include "pls4d/core/error.hpp"
#include "pls4d/tracking/tracker_interface.hpp"

namespace pls4d::tracking {
namespace {

std::unique_ptr<TrackerInterface> kalman(TrackerOptions o = {}) {
  o.tracker = TrackerKind::kKalman;
  return CreateTracker(o, LabelConfig::loadDefault());
}

// Runs single-scan volumes (tau = 1) of the scene; returns per object the id of each frame it
// is visible in (0 while unconfirmed).
std::map<std::uint32_t, std::vector<std::uint32_t>> run(TrackerInterface& tracker, const std::vector<test::MovingObject>& objects,
                                                        int frames) {
  std::map<std::uint32_t, std::vector<std::uint32_t>> history;
  for (int f = 0; f < frames; ++f) {
    const auto v = test::makeVolume({test::makeScan(objects, f, 150, 4)}, 0, 1, 0.0, static_cast<std::uint32_t>(f));
    auto in = v.input("00", static_cast<FrameIndex>(f));
    std::vector<FrameIndex> frame(v.gt.size(), static_cast<FrameIndex>(f));
    in.source_frame = frame.data();
    const auto r = tracker.track(in);
    bool consistent = true;
    for (const auto& [object, id] : test::currentIds(v, r, 0, &consistent)) history[object].push_back(id);
    EXPECT_TRUE(consistent);
  }
  return history;
}

}  // namespace

TEST(KalmanTrackerTest, TracksConstantVelocityObjectsWithPersistentIdsAfterBirth) {
  std::vector<test::MovingObject> objects(4);
  objects[0].start = {-40, 0, 0}, objects[0].velocity = {1.5f, 0, 0};
  objects[1].start = {40, 6, 0}, objects[1].velocity = {-1.5f, 0, 0};  // passes object 0 in the next lane
  objects[2].start = {0, -30, 0}, objects[2].velocity = {0, 1.0f, 0};
  objects[3].start = {10, 20, 0}, objects[3].velocity = {0.3f, 0.3f, 0};
  auto tracker = kalman();  // min_hits 2
  const auto history = run(*tracker, objects, 50);
  std::set<std::uint32_t> all;
  for (const auto& [object, ids] : history) {
    ASSERT_EQ(ids.size(), 50u);
    EXPECT_EQ(ids[0], 0u) << "unconfirmed at birth";
    const std::set<std::uint32_t> later(ids.begin() + 1, ids.end());
    EXPECT_EQ(later.size(), 1u) << "object " << object;
    EXPECT_NE(*later.begin(), 0u);
    all.insert(*later.begin());
  }
  EXPECT_EQ(all.size(), 4u);
}

TEST(KalmanTrackerTest, PredictionBridgesOcclusionShorterThanMaxAge) {
  for (const int gap : {4, 8}) {
    std::vector<test::MovingObject> objects(1);
    objects[0].start = {-20, 0, 0}, objects[0].velocity = {1.0f, 0.2f, 0};
    objects[0].hidden = {{20, 20 + gap - 1}};
    auto tracker = kalman();  // max_age 5
    const auto ids = run(*tracker, objects, 40)[1];
    const std::uint32_t before = ids[19], after = ids.back();
    EXPECT_NE(before, 0u);
    if (gap <= 5) {
      EXPECT_EQ(after, before) << "gap " << gap;
    } else {
      EXPECT_NE(after, before) << "gap " << gap;
      EXPECT_NE(after, 0u);
    }
  }
}

TEST(KalmanTrackerTest, NeedsXyz) {
  auto tracker = kalman();
  const auto v = test::makeVolume({test::makeScan({}, 0, 10, 1)}, 0, 1, 0.0, 1);
  auto in = v.input("00", 0);
  in.xyz = nullptr;
  EXPECT_THROW(tracker->track(in), Error);
}

}  // namespace pls4d::tracking
