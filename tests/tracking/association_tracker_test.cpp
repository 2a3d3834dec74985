#include <set>
#include <string>

#include <gtest/gtest.h>

#include "moving_scene.hpp"
#include "pls4d/clustering/clusterer.hpp"
#include "pls4d/clustering/oracle_outputs.hpp"
#include "pls4d/core/error.hpp"
#include "pls4d/core/ids.hpp"
#include "pls4d/tracking/tracker_interface.hpp"

namespace pls4d::tracking {
namespace {

const float kOrigin[3] = {0.0f, 0.0f, 0.0f};

std::unique_ptr<TrackerInterface> association(TrackerOptions o = {}) {
  o.tracker = TrackerKind::kAssociation;
  return CreateTracker(o, LabelConfig::loadDefault());
}

// Adds `count` points of scan `frame` starting at source index `first`, all in local instance `local`.
void addPoints(test::Volume& v, FrameIndex frame, std::uint32_t first, std::uint32_t count, std::uint32_t local) {
  for (std::uint32_t i = 0; i < count; ++i) {
    v.add(frame, first + i, local, kOrigin);
    v.instance.push_back(local);
  }
}

std::set<std::uint32_t> idsOf(const TrackResult& r) {
  std::set<std::uint32_t> s;
  for (const auto id : r.track_id)
    if (id) s.insert(id);
  return s;
}

std::uint32_t idAt(const test::Volume& v, const TrackResult& r, FrameIndex frame, std::uint32_t index) {
  for (std::size_t i = 0; i < v.gt.size(); ++i)
    if (v.source_frame[i] == frame && v.source_index[i] == index) return r.track_id[i];
  ADD_FAILURE() << "no point " << frame << "/" << index;
  return 0;
}

}  // namespace

TEST(VolumeAssociationTest, IdsPersistOverHundredFramesThroughOcclusionAndReentry) {
  std::vector<test::MovingObject> objects(5);
  objects[0].start = {-50, -20, 0}, objects[0].velocity = {1.0f, 0, 0};
  objects[1].start = {-50, -5, 0}, objects[1].velocity = {0.8f, 0, 0};
  objects[2].start = {50, 10, 0}, objects[2].velocity = {-1.2f, 0, 0};
  objects[3].start = {-40, 25, 0}, objects[3].velocity = {0.6f, 0, 0};
  objects[3].hidden = {{40, 41}};  // shorter than the window: bridged by the scans both volumes hold
  objects[4].start = {-30, 40, 0}, objects[4].velocity = {0.7f, 0, 0};
  objects[4].hidden = {{60, 79}};  // leaves view and comes back: a new id
  std::vector<test::Scan> scans;
  for (int f = 0; f < 100; ++f) scans.push_back(test::makeScan(objects, f, 200, 3));

  auto tracker = association();
  std::map<std::uint32_t, std::vector<std::uint32_t>> history;  // object -> id per visible frame
  for (int f = 0; f < 100; ++f) {
    const auto v = test::makeVolume(scans, f, 4, 0.4, 5);
    const auto r = tracker->track(v.input("00", static_cast<FrameIndex>(f)));
    bool consistent = true;
    const auto ids = test::currentIds(v, r, static_cast<FrameIndex>(f), &consistent);
    ASSERT_TRUE(consistent) << "frame " << f;
    std::set<std::uint32_t> seen;
    for (const auto& [object, id] : ids) {
      ASSERT_NE(id, 0u) << "object " << object << " frame " << f;
      ASSERT_TRUE(seen.insert(id).second) << "two objects share id " << id << " at frame " << f;
      history[object].push_back(id);
    }
  }
  for (std::uint32_t object = 1; object <= 4; ++object) {
    const std::set<std::uint32_t> distinct(history[object].begin(), history[object].end());
    EXPECT_EQ(distinct.size(), 1u) << "object " << object;
  }
  const auto& h5 = history[5];
  ASSERT_EQ(h5.size(), 80u);
  EXPECT_EQ(std::set<std::uint32_t>(h5.begin(), h5.begin() + 60).size(), 1u);
  EXPECT_EQ(std::set<std::uint32_t>(h5.begin() + 60, h5.end()).size(), 1u);
  EXPECT_NE(h5.front(), h5.back());
  std::set<std::uint32_t> all;
  for (const auto& kv : history) all.insert(kv.second.begin(), kv.second.end());
  EXPECT_EQ(all.size(), 6u);  // five objects plus the re-entered one
}

TEST(VolumeAssociationTest, IdsPersistWhenInstancesComeFromTheClusterer) {
  std::vector<test::MovingObject> objects(3);
  objects[0].start = {0, 0, 0}, objects[0].velocity = {0.5f, 0, 0};
  objects[1].start = {0, 12, 0}, objects[1].velocity = {0.4f, 0.1f, 0};
  objects[2].start = {30, -12, 0}, objects[2].velocity = {-0.5f, 0, 0};
  std::vector<test::Scan> scans;
  for (int f = 0; f < 30; ++f) scans.push_back(test::makeScan(objects, f, 200, 9));
  const clustering::Clusterer clusterer(clustering::ClusteringOptions{});
  auto tracker = association();
  std::map<std::uint32_t, std::set<std::uint32_t>> ids_of_object;
  for (int f = 0; f < 30; ++f) {
    auto v = test::makeVolume(scans, f, 4, 0.3, 2);
    std::vector<float> time(v.gt.size());
    for (std::size_t i = 0; i < time.size(); ++i) time[i] = static_cast<float>(f - static_cast<int>(v.source_frame[i]));
    clustering::OracleOptions oo;
    oo.seed = static_cast<std::uint32_t>(f);
    const auto out = clustering::makeOracleOutputs(v.xyz.data(), v.gt.size(), v.gt.data(), oo);
    v.instance = clusterer.cluster(clustering::oracleInput(out, v.xyz.data(), time.data(), v.semantic.data(), v.gt.size())).instance;
    const auto r = tracker->track(v.input("00", static_cast<FrameIndex>(f)));
    bool consistent = true;
    for (const auto& [object, id] : test::currentIds(v, r, static_cast<FrameIndex>(f), &consistent, true)) ids_of_object[object].insert(id);
    EXPECT_TRUE(consistent) << "frame " << f;
  }
  for (const auto& [object, ids] : ids_of_object) EXPECT_EQ(ids.size(), 1u) << "object " << object;
}

TEST(VolumeAssociationTest, MergeKeepsTheHigherIouTrackAndEndsTheOther) {
  auto tracker = association();
  test::Volume v0;
  addPoints(v0, 0, 0, 120, 1);    // A
  addPoints(v0, 0, 120, 60, 2);   // B
  const auto r0 = tracker->track(v0.input("00", 0));
  const std::uint32_t a = idAt(v0, r0, 0, 0), b = idAt(v0, r0, 0, 120);
  ASSERT_NE(a, b);
  test::Volume v1;  // both scan-0 groups now one instance: IoU(A) = 120/180, IoU(B) = 60/180
  addPoints(v1, 0, 0, 180, 7);
  addPoints(v1, 1, 0, 100, 7);
  const auto r1 = tracker->track(v1.input("00", 1));
  EXPECT_EQ(idsOf(r1), (std::set<std::uint32_t>{a}));
}

TEST(VolumeAssociationTest, SplitKeepsTheIdOnTheHigherIouPartAndGivesTheOtherANewId) {
  auto tracker = association();
  test::Volume v0;
  addPoints(v0, 0, 0, 200, 1);
  const auto r0 = tracker->track(v0.input("00", 0));
  const std::uint32_t t = idAt(v0, r0, 0, 0);
  test::Volume v1;  // the instance splits 140 / 60 on scan 0
  addPoints(v1, 0, 0, 140, 3);
  addPoints(v1, 0, 140, 60, 4);
  addPoints(v1, 1, 0, 100, 3);
  addPoints(v1, 1, 100, 100, 4);
  const auto r1 = tracker->track(v1.input("00", 1));
  EXPECT_EQ(idAt(v1, r1, 0, 0), t);
  EXPECT_EQ(idAt(v1, r1, 1, 0), t);
  const std::uint32_t other = idAt(v1, r1, 0, 140);
  EXPECT_NE(other, 0u);
  EXPECT_NE(other, t);
  EXPECT_EQ(idAt(v1, r1, 1, 100), other);
}

TEST(VolumeAssociationTest, TrackUnmatchedForAtMostMaxAgeStepsIsRevivedLongerEnds) {
  for (const int absent : {5, 6}) {
    auto tracker = association();  // max_age 5
    test::Volume v0;
    addPoints(v0, 0, 0, 100, 1);
    const auto r0 = tracker->track(v0.input("00", 0));
    const std::uint32_t x = idAt(v0, r0, 0, 0);
    for (int s = 1; s <= absent; ++s) {
      test::Volume empty;  // one ground point of scan 0 keeps it in the window; the object is unseen
      addPoints(empty, 0, 500, 1, 0);
      addPoints(empty, static_cast<FrameIndex>(s), 0, 50, 0);
      tracker->track(empty.input("00", static_cast<FrameIndex>(s)));
    }
    test::Volume back;
    addPoints(back, 0, 0, 100, 2);
    const auto frame = static_cast<FrameIndex>(absent + 1);
    addPoints(back, frame, 0, 100, 2);
    const auto r = tracker->track(back.input("00", frame));
    if (absent <= 5) {
      EXPECT_EQ(idAt(back, r, frame, 0), x) << "absent " << absent;
    } else {
      EXPECT_NE(idAt(back, r, frame, 0), x) << "absent " << absent;
    }
  }
}

TEST(VolumeAssociationTest, MinimumSizesGateTheMatch) {
  auto o = TrackerOptions{};
  o.min_output_points = 0;
  auto tracker = association(o);
  test::Volume v0;
  addPoints(v0, 0, 0, 60, 1);
  const auto r0 = tracker->track(v0.input("00", 0));
  test::Volume v1;  // only 40 shared points: not more than min_current_points 50
  addPoints(v1, 0, 0, 40, 1);
  addPoints(v1, 1, 0, 100, 1);
  const auto r1 = tracker->track(v1.input("00", 1));
  EXPECT_NE(idAt(v1, r1, 1, 0), idAt(v0, r0, 0, 0));
}

TEST(VolumeAssociationTest, NewSequenceResetsTracksAndIdsStayUnique) {
  auto tracker = association();
  test::Volume v;
  addPoints(v, 0, 0, 100, 1);
  const auto first = idsOf(tracker->track(v.input("00", 0)));
  const auto second = idsOf(tracker->track(v.input("01", 0)));  // same points, other sequence
  ASSERT_EQ(first.size(), 1u);
  ASSERT_EQ(second.size(), 1u);
  EXPECT_NE(*first.begin(), *second.begin());
  const auto third = idsOf(tracker->track(v.input("02", 0)));
  EXPECT_TRUE(third.count(*first.begin()) == 0 && third.count(*second.begin()) == 0);
}

TEST(VolumeAssociationTest, RejectsFramesThatDoNotIncrease) {
  auto tracker = association();
  test::Volume v;
  addPoints(v, 3, 0, 10, 0);
  tracker->track(v.input("00", 3));
  try {
    tracker->track(v.input("00", 3));
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kInvalidArgument);
    EXPECT_NE(std::string(e.what()).find("current_frame"), std::string::npos);
  }
}

TEST(VolumeAssociationTest, LabelsEncodeTrackAndRawClassAndDropSmallInstancesPerScan) {
  const auto labels = LabelConfig::loadDefault();
  auto tracker = association();
  test::Volume v;
  addPoints(v, 0, 0, 10, 1);   // past scan: 10 points of the instance (< 25)
  addPoints(v, 1, 0, 30, 1);   // current scan: 30 points (>= 25)
  addPoints(v, 1, 30, 5, 0);   // ground
  for (std::size_t i = v.gt.size() - 5; i < v.gt.size(); ++i) v.semantic[i] = 9;
  const auto in = v.input("00", 1);
  const auto r = tracker->track(in);
  const std::uint32_t id = idAt(v, r, 1, 0);
  ASSERT_NE(id, 0u);
  const auto current = scanLabels(in, r, 1, 40, 0xDEADu);
  EXPECT_EQ(current[0], encodeLabel(labels.toRaw(1), id));
  EXPECT_EQ(current[30], encodeLabel(labels.toRaw(9), 0));
  EXPECT_EQ(current[39], 0xDEADu);  // not in the volume
  const auto past = scanLabels(in, r, 0, 10);
  EXPECT_EQ(past[0], encodeLabel(labels.toRaw(1), 0));  // too small in that scan
  EXPECT_THROW(scanLabels(in, r, 1, 20), Error);         // index 30 beyond a 20-point scan
}

TEST(VolumeAssociationTest, RejectsMissingFieldsAndUnknownClasses) {
  auto tracker = association();
  test::Volume v;
  addPoints(v, 0, 0, 3, 1);
  auto in = v.input("00", 0);
  in.source_index = nullptr;
  try {
    tracker->track(in);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("source_index"), std::string::npos);
  }
  v.semantic[1] = 200;
  try {
    tracker->track(v.input("00", 1));
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("semantic[1]"), std::string::npos) << e.what();
  }
}

}  // namespace pls4d::tracking

namespace pls4d::tracking {

TEST(VolumeAssociationTest, IdsStartAtFirstTrackId) {
  std::vector<test::MovingObject> objects(2);
  objects[0].start = {-10, -5, 0}, objects[0].velocity = {0.5f, 0, 0};
  objects[1].start = {10, 5, 0}, objects[1].velocity = {-0.5f, 0, 0};
  std::vector<test::Scan> scans = {test::makeScan(objects, 0, 200, 3)};
  TrackerOptions o;
  o.first_track_id = 21;
  auto tracker = association(o);
  const auto v = test::makeVolume(scans, 0, 4, 0.4, 5);
  const auto r = tracker->track(v.input("00", 0));
  EXPECT_EQ(idsOf(r), (std::set<std::uint32_t>{21, 22}));
}

// A volume whose past points hold none of an object (the sampler kept none: low objectness)
// gives overlap nothing to match; the centroid gate then keeps the object's id, and only an
// instance near a track's last centroid takes it.
TEST(VolumeAssociationTest, TheCentroidGateKeepsIdsWhereOverlapHasNoPastPoints) {
  std::vector<test::MovingObject> objects(3);
  objects[0].start = {-20, -10, 0}, objects[0].velocity = {1.0f, 0, 0};
  objects[1].start = {20, 10, 0}, objects[1].velocity = {-1.2f, 0, 0};
  objects[2].start = {0, 30, 0}, objects[2].velocity = {0.5f, 0, 0}, objects[2].last = 9;
  std::vector<test::Scan> scans;
  for (int f = 0; f < 20; ++f) scans.push_back(test::makeScan(objects, f, 200, 3));
  const auto run = [&](double gate) {
    TrackerOptions o;
    o.association.centroid_gate_m = gate;
    auto tracker = association(o);
    std::map<std::uint32_t, std::set<std::uint32_t>> ids;  // object -> ids it had
    for (int f = 0; f < 20; ++f) {
      const auto v = test::makeVolume(scans, f, 4, 0.0, 5);  // the current scan alone
      const auto r = tracker->track(v.input("00", static_cast<FrameIndex>(f)));
      bool consistent = true;
      for (const auto& [object, id] : test::currentIds(v, r, static_cast<FrameIndex>(f), &consistent)) ids[object].insert(id);
      EXPECT_TRUE(consistent);
    }
    return ids;
  };
  const auto overlap_only = run(0.0);
  EXPECT_EQ(overlap_only.at(1).size(), 20u);  // a new id in every volume
  const auto gated = run(3.0);
  for (std::uint32_t object = 1; object <= 3; ++object) EXPECT_EQ(gated.at(object).size(), 1u) << "object " << object;
  std::set<std::uint32_t> all;
  for (const auto& [object, set] : gated) all.insert(set.begin(), set.end());
  EXPECT_EQ(all.size(), 3u);  // and no two objects share one
  // A gate shorter than the objects' motion per frame (1-1.2 m) matches nothing.
  EXPECT_EQ(run(0.5).at(1).size(), 20u);
}

}  // namespace pls4d::tracking
