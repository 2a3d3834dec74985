// Checks against the real SemanticKITTI frames of ../shared/data/semantickitti-mini (skipped
// when absent). The expected instance counts are the ones its README states.
#include <algorithm>
#include <iostream>
#include <numeric>
#include <map>
#include <set>
#include <utility>

#include <gtest/gtest.h>

#include "pls4d/core/ids.hpp"
#include "pls4d/core/label_config.hpp"
#include "pls4d/kitti/sequence.hpp"
#include "pls4d/testing/test_paths.hpp"

namespace pls4d::kitti {
namespace {

using Object = std::pair<std::uint32_t, std::uint32_t>;  // (raw semantic, instance)

constexpr std::uint32_t kRawCar = 10;
constexpr std::uint32_t kFirstMovingRaw = 252;
constexpr std::uint32_t kLastMovingRaw = 259;
constexpr std::size_t kMinObjectPoints = 50;

// World-frame centroid of each (semantic, instance > 0) object with enough points in a frame.
std::map<Object, Eigen::Vector3d> objectCentroids(const Frame& frame) {
  std::map<Object, std::pair<Eigen::Vector3d, std::size_t>> sums;
  for (std::size_t i = 0; i < frame.labels.size(); ++i) {
    const std::uint32_t inst = instanceOf(frame.labels[i]);
    if (inst == 0) continue;
    auto& [sum, n] = sums.try_emplace({semanticOf(frame.labels[i]), inst}, Eigen::Vector3d::Zero(), 0).first->second;
    sum += frame.cloud.xyz(i).cast<double>();
    ++n;
  }
  std::map<Object, Eigen::Vector3d> centroids;
  for (const auto& [object, acc] : sums) {
    if (acc.second >= kMinObjectPoints) centroids[object] = frame.pose * (acc.first / static_cast<double>(acc.second));
  }
  return centroids;
}

// The README's eight sequences: the city and residential drives 00, 04, 06, 07 with many
// objects, and 01 (highway), 02, 09, 10 (country roads), mostly stuff.
const std::vector<SequenceId> kSequences{"00", "01", "02", "04", "06", "07", "09", "10"};
constexpr std::size_t kFramesPerSequence = 10;

TEST(RealDataTest, DatasetListsTheEightSequences) {
  PLS4D_REQUIRE_REAL_DATA(root);
  const Dataset data(root);
  EXPECT_EQ(data.sequenceIds(), kSequences);
  for (const auto& id : data.sequenceIds()) {
    const auto seq = data.sequence(id);
    EXPECT_EQ(seq.size(), kFramesPerSequence) << id;
    EXPECT_TRUE(seq.hasLabels()) << id;
    EXPECT_TRUE(seq.hasPoses()) << id;
  }
}

TEST(RealDataTest, ReadsAllFramesWithLabelsMatchingPointsAndKnownIds) {
  PLS4D_REQUIRE_REAL_DATA(root);
  const auto config = LabelConfig::loadDefault();
  const Dataset data(root);
  std::size_t frames = 0;
  for (const auto& id : data.sequenceIds()) {
    const auto seq = data.sequence(id);
    double previous_stamp = -1.0;
    for (std::size_t i = 0; i < seq.size(); ++i) {
      const Frame f = seq.frame(i);
      SCOPED_TRACE(seq.scanPath(i).string());
      // The README: about 120k to 127k points per full HDL-64E scan.
      EXPECT_GE(f.cloud.size(), 110000u);
      EXPECT_LE(f.cloud.size(), 135000u);
      ASSERT_EQ(f.labels.size(), f.cloud.size());
      std::set<std::uint32_t> unknown;
      for (std::uint32_t l : f.labels) {
        if (!config.isKnownRaw(semanticOf(l))) unknown.insert(semanticOf(l));
      }
      EXPECT_TRUE(unknown.empty()) << "unknown raw id " << *unknown.begin();
      EXPECT_GT(f.stamp, previous_stamp);
      previous_stamp = f.stamp;
      ++frames;
    }
  }
  EXPECT_EQ(frames, kSequences.size() * kFramesPerSequence);
}

TEST(RealDataTest, ThingObjectCountsMatchTheDataReadme) {
  PLS4D_REQUIRE_REAL_DATA(root);
  const auto config = LabelConfig::loadDefault();
  const std::map<SequenceId, std::size_t> readme{{"00", 16}, {"01", 5}, {"02", 1}, {"04", 19},
                                                 {"06", 31}, {"07", 41}, {"09", 4},  {"10", 2}};
  const Dataset data(root);
  for (const auto& [id, expected] : readme) {
    const auto seq = data.sequence(id);
    // The README counts objects = distinct (raw semantic, instance > 0) pairs over the 10 frames,
    // all of them things; every instance id in these labels belongs to a thing class.
    std::set<Object> things, with_instance;
    for (std::size_t i = 0; i < seq.size(); ++i) {
      for (std::uint32_t l : seq.labels(i)) {
        if (instanceOf(l) == 0) continue;
        with_instance.insert({semanticOf(l), instanceOf(l)});
        if (config.isThing(config.toLearning(semanticOf(l)))) things.insert({semanticOf(l), instanceOf(l)});
      }
    }
    EXPECT_EQ(things.size(), expected) << "sequence " << id;
    EXPECT_EQ(with_instance, things) << "sequence " << id << ": a stuff point carries an instance id";
  }
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

double mean(const std::vector<double>& v) {
  return v.empty() ? 0.0 : std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

// What the data shows (10 frames x 8 sequences): with the poses, a parked car's centroid steps
// about 0.1 m between frames, but a few percent of steps reach 0.6-1.2 m (cars at 20-35 m on the
// highway of 04, where the visible side changes and the unsynchronised sweep smears them). The
// moving objects include a pedestrian (~0.1 m per frame) and a slow car, so "moving" is asserted
// against typical parked motion, not against a fixed 0.5 m.
TEST(RealDataTest, ParkedCarsStayStillInTheWorldWhileMovingObjectsMove) {
  PLS4D_REQUIRE_REAL_DATA(root);
  const Dataset data(root);
  std::vector<double> parked;
  std::map<std::pair<SequenceId, Object>, std::vector<double>> moving;
  for (const auto& id : data.sequenceIds()) {
    const auto seq = data.sequence(id);
    std::vector<double> aligned, unaligned, ego;
    Frame previous = seq.frame(0);
    for (std::size_t i = 1; i < seq.size(); ++i) {
      Frame current = seq.frame(i);
      const auto before = objectCentroids(previous), now = objectCentroids(current);
      ego.push_back((current.pose.translation() - previous.pose.translation()).norm());
      for (const auto& [object, c] : now) {
        const auto it = before.find(object);
        if (it == before.end()) continue;
        const double step = (c - it->second).norm();
        if (object.first == kRawCar) aligned.push_back(step);
        if (object.first >= kFirstMovingRaw && object.first <= kLastMovingRaw) moving[{id, object}].push_back(step);
      }
      // The same steps in the sensor frame, to show that the poses are what keeps parked cars still.
      previous.pose = current.pose = Pose::Identity();
      const auto before_local = objectCentroids(previous), now_local = objectCentroids(current);
      for (const auto& [object, c] : now_local) {
        const auto it = before_local.find(object);
        if (object.first == kRawCar && it != before_local.end()) unaligned.push_back((c - it->second).norm());
      }
      previous = std::move(current);
      previous.pose = seq.pose(i);
    }
    std::cout << "sequence " << id << ": ego " << mean(ego) << " m/frame, parked-car step median " << median(aligned)
              << " m with poses, " << median(unaligned) << " m without\n";
    // Only where the car moves and passes parked cars: 01, 02 and 10 have none (their objects
    // are moving cars), so there is nothing to compare.
    if (mean(ego) > 0.5 && aligned.size() >= 10) {
      EXPECT_LT(median(aligned), median(unaligned) / 3.0) << "sequence " << id;
    }
    parked.insert(parked.end(), aligned.begin(), aligned.end());
  }
  ASSERT_GE(parked.size(), 100u);
  ASSERT_GE(moving.size(), 4u);
  const auto still = std::count_if(parked.begin(), parked.end(), [](double d) { return d < 0.5; });
  EXPECT_GE(static_cast<double>(still), 0.9 * static_cast<double>(parked.size()));
  EXPECT_LT(median(parked), 0.2);
  std::vector<double> all_moving;
  for (const auto& [key, steps] : moving) {
    // Each moving object, even the pedestrian, steps more than a typical parked car.
    EXPECT_GT(median(steps), median(parked)) << "sequence " << key.first << " object " << key.second.first << "/"
                                             << key.second.second;
    all_moving.insert(all_moving.end(), steps.begin(), steps.end());
  }
  EXPECT_GT(mean(all_moving), 5.0 * mean(parked));
  std::cout << "parked-car steps: " << parked.size() << ", " << still << " under 0.5 m, median " << median(parked)
            << " m, mean " << mean(parked) << " m; moving objects: " << moving.size() << ", mean step "
            << mean(all_moving) << " m\n";
}

TEST(RealDataTest, PredictionsRoundTripIntoATempDir) {
  PLS4D_REQUIRE_REAL_DATA(root);
  const Dataset data(root);
  const auto seq = data.sequence("04");
  const auto labels = seq.labels(3);
  testing::TempDir out;
  writePrediction(out.path(), "04", 3, labels);
  EXPECT_EQ(readPrediction(out.path(), "04", 3, labels.size()), labels);
}

}  // namespace
}  // namespace pls4d::kitti
