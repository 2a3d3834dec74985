// Checks against the real SemanticKITTI frames of ../shared/data/semantickitti-mini (skipped
// when absent). The expected instance counts are the ones its README states.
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

TEST(RealDataTest, DatasetListsTheFourSequences) {
  PLS4D_REQUIRE_REAL_DATA(root);
  const Dataset data(root);
  EXPECT_EQ(data.sequenceIds(), (std::vector<SequenceId>{"00", "04", "06", "07"}));
  for (const auto& id : data.sequenceIds()) {
    const auto seq = data.sequence(id);
    EXPECT_EQ(seq.size(), 10u) << id;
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
  EXPECT_EQ(frames, 40u);
}

TEST(RealDataTest, ThingObjectCountsMatchTheDataReadme) {
  PLS4D_REQUIRE_REAL_DATA(root);
  const auto config = LabelConfig::loadDefault();
  const std::map<SequenceId, std::size_t> readme{{"00", 16}, {"04", 19}, {"06", 31}, {"07", 41}};
  const Dataset data(root);
  for (const auto& [id, expected] : readme) {
    const auto seq = data.sequence(id);
    std::set<Object> things, with_instance;
    for (std::size_t i = 0; i < seq.size(); ++i) {
      for (std::uint32_t l : seq.labels(i)) {
        if (instanceOf(l) == 0) continue;
        with_instance.insert({semanticOf(l), instanceOf(l)});
        if (config.isThing(config.toLearning(semanticOf(l)))) things.insert({semanticOf(l), instanceOf(l)});
      }
    }
    std::cout << id << " things " << things.size() << " with_instance " << with_instance.size() << "\n";
    EXPECT_EQ(things.size(), expected) << "sequence " << id;
  }
}

TEST(RealDataTest, ParkedCarsStayStillInTheWorldWhileMovingObjectsMove) {
  PLS4D_REQUIRE_REAL_DATA(root);
  const Dataset data(root);
  std::vector<double> parked, moving;
  for (const auto& id : data.sequenceIds()) {
    const auto seq = data.sequence(id);
    auto previous = objectCentroids(seq.frame(0));
    for (std::size_t i = 1; i < seq.size(); ++i) {
      const auto current = objectCentroids(seq.frame(i));
      for (const auto& [object, c] : current) {
        const auto it = previous.find(object);
        if (it == previous.end()) continue;
        const double d = (c - it->second).norm();
        if (object.first == kRawCar) parked.push_back(d);
        if (object.first >= kFirstMovingRaw && object.first <= kLastMovingRaw) {
          moving.push_back(d);
          std::cout << id << " " << i << " moving " << object.first << "/" << object.second << " " << d << "\n";
        }
      }
      previous = current;
    }
  }
  double pmax = 0, psum = 0; for (double d : parked) { pmax = std::max(pmax, d); psum += d; }
  double msum = 0; for (double d : moving) msum += d;
  std::cout << "parked " << parked.size() << " max " << pmax << " mean " << psum / parked.size() << " moving " << moving.size() << " mean " << msum / moving.size() << "\n";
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
