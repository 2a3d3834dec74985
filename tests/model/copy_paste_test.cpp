#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "pls4d/core/error.hpp"
#include "pls4d/core/ids.hpp"
#include "pls4d/core/label_config.hpp"
#include "pls4d/model/copy_paste.hpp"

namespace pls4d::model {
namespace {

constexpr std::uint32_t kCar = 10, kRoad = 40, kBuilding = 50, kFence = 51;
const Eigen::Vector3f kSensor(0, 0, 1.73f);

struct Scan {
  std::vector<float> xyz;  // stride 4
  std::vector<std::uint32_t> labels;
  std::vector<float> objectness;
  void add(float x, float y, float z, std::uint32_t label, float obj = 0.0f, float remission = 0.0f) {
    xyz.insert(xyz.end(), {x, y, z, remission});
    labels.push_back(label);
    objectness.push_back(obj);
  }
};

// The side of a car 10 m ahead that faces the sensor: 2 m wide, from 0.2 m to 1.5 m up, as
// densely as an HDL-64E sees it there (3 cm across, 5 cm up).
constexpr int kAcross = 67, kUp = 27;
void addCarFace(Scan& s, std::uint32_t id) {
  for (int i = 0; i < kAcross; ++i)
    for (int k = 0; k < kUp; ++k) s.add(10.0f, -1.0f + 0.03f * i, 0.2f + 0.05f * k, kCar | (id << 16), 0.5f, 0.42f);
}

InstanceBank carBank(const LabelConfig& classes, const CopyPasteOptions& o) {
  Scan s;
  addCarFace(s, 3);
  for (int i = 0; i < 10; ++i) s.add(5.0f + i, 3.0f, 0.0f, kRoad);  // stuff: not an instance
  for (int i = 0; i < 10; ++i) s.add(20.0f, 0.1f * i, 1.0f, kCar | (4u << 16));  // too few points
  for (int i = 0; i < 10; ++i) s.add(1.0f, 1.0f, 1.0f, kCar);  // no instance id
  InstanceBank bank;
  bank.addScan(s.xyz.data(), 4, s.labels.size(), s.labels.data(), s.objectness.data(), Eigen::Matrix3f::Identity(),
               kSensor, classes, o);
  return bank;
}

// A road grid around the sensor (offset t), 0.25 m spacing, out to `radius`.
void addRoad(VolumePoints& v, float radius, float t) {
  for (float x = -radius; x <= radius; x += 0.25f)
    for (float y = -radius; y <= radius; y += 0.25f) {
      if (x * x + y * y > radius * radius) continue;
      v.xyz.insert(v.xyz.end(), {x, y, 0.0f});
      v.features.insert(v.features.end(), {-1.73f, t, 0.0f, 0.2f});
      v.labels.push_back(kRoad);
    }
}

// A vertical ring of `label` points around the sensor at `radius`, 0 to `height` m.
void addRing(VolumePoints& v, float radius, float height, std::uint32_t label) {
  for (float a = 0; a < 6.2831853f; a += 0.001f) {  // a third of an azimuth bin
    for (float z = 0; z <= height; z += 0.03f) {
      v.xyz.insert(v.xyz.end(), {radius * std::cos(a), radius * std::sin(a), z});
      v.features.insert(v.features.end(), {z - 1.73f, 0.0f, 0.0f, 0.3f});
      v.labels.push_back(label);
    }
  }
}

std::vector<std::size_t> withId(const VolumePoints& v, std::uint32_t id) {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < v.size(); ++i)
    if (instanceOf(v.labels[i]) == id) out.push_back(i);
  return out;
}

// Every test pastes from the bank of one car face into a scene it builds.
class CopyPasteTest : public ::testing::Test {
 protected:
  const LabelConfig classes = LabelConfig::loadDefault();
  const CopyPasteOptions o;
  const InstanceBank bank = carBank(classes, o);
};

TEST_F(CopyPasteTest, TheBankKeepsThingInstancesWithEnoughPointsRelativeToTheirSensor) {
  ASSERT_EQ(bank.size(), 1u);
  EXPECT_EQ(bank[0].semantic, kCar);
  EXPECT_EQ(bank[0].points.size(), static_cast<std::size_t>(kAcross * kUp));
  EXPECT_FLOAT_EQ(bank[0].points[0].z(), 0.2f - 1.73f);
  EXPECT_FLOAT_EQ(bank[0].objectness[0], 0.5f);
  EXPECT_NEAR(bank[0].remission[0], 0.42f, 0.5f / 255.0f);  // in the volume's 1/255 steps
}

TEST_F(CopyPasteTest, APastedInstanceKeepsItsRangeStandsOnTheGroundInEveryScanWithANewId) {
  VolumePoints v;
  addRoad(v, 20.0f, 0.0f);
  addRoad(v, 20.0f, 1.0f);
  const std::size_t before = v.size();
  VolumeSensors sensors;
  // The current sensor pitched 2 degrees; the past one a metre back and 5 cm lower, where the
  // volume kept half of that scan's things.
  const float pitch = 0.0349f;
  sensors.current_rotation = Eigen::AngleAxisf(pitch, Eigen::Vector3f::UnitY()).toRotationMatrix();
  sensors.positions = {kSensor, kSensor + Eigen::Vector3f(-1.0f, 0, -0.05f)};
  sensors.thing_keep_rate = {1.0f, 0.5f};
  std::mt19937_64 rng(5);
  ASSERT_EQ(pasteInstances(v, sensors, bank, classes, o, 1, rng), 1);
  const auto pasted = withId(v, 0xF000);
  int per_offset[2] = {0, 0};
  float lowest = 1e9f;
  const Eigen::Vector3f z_axis = sensors.current_rotation.col(2);
  for (const auto i : pasted) {
    EXPECT_EQ(semanticOf(v.labels[i]), kCar);
    const float* f = &v.features[VolumePoints::kFeatures * i];
    EXPECT_FLOAT_EQ(f[2], 0.5f);
    EXPECT_FLOAT_EQ(f[3], bank[0].remission[0]);  // the instance's own remission
    const Eigen::Map<const Eigen::Vector3f> p(&v.xyz[3 * i]);
    EXPECT_NEAR(f[0], z_axis.dot(p - kSensor), 1e-5f);  // z in the current sensor frame
    const float range = (p - kSensor).norm();
    EXPECT_GE(range, 10.0f - 0.3f);  // the face was 10 to 10.2 m away, and stays so (up to the ground shift)
    EXPECT_LE(range, 10.2f + 0.3f);
    ++per_offset[static_cast<int>(f[1])];
    lowest = std::min(lowest, p.z());
  }
  EXPECT_GT(per_offset[0], kAcross * kUp * 3 / 4);  // a few face points may hide behind the road
  EXPECT_NEAR(per_offset[1], per_offset[0] / 2, per_offset[0] / 8);  // thinned as the volume thinned that scan
  EXPECT_NEAR(lowest, 0.0f, 1e-4f);  // moved onto the road
  // The road behind the car, seen from each sensor, is gone; elsewhere the road is kept.
  EXPECT_LT(v.size() - pasted.size(), before);
  EXPECT_GT(v.size() - pasted.size(), before * 9 / 10);
  // The road kept its own features through the removal of the hidden points.
  ASSERT_EQ(v.features.size(), VolumePoints::kFeatures * v.size());
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (semanticOf(v.labels[i]) == kRoad) {
      EXPECT_FLOAT_EQ(v.features[VolumePoints::kFeatures * i + 3], 0.2f);
    }
  }
}

// A point's origin (its index before pasting) stays with it through the removal of the hidden
// points, and a pasted point has none: the trainer maps predictions back to the scans by it.
TEST_F(CopyPasteTest, EachPointKeepsItsOriginAndPastedPointsHaveNone) {
  VolumePoints v;
  addRoad(v, 20.0f, 0.0f);
  const VolumePoints before = v;
  v.origin.resize(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) v.origin[i] = static_cast<std::uint32_t>(i);
  VolumeSensors sensors;
  sensors.positions = {kSensor};
  sensors.thing_keep_rate = {1.0f};
  std::mt19937_64 rng(5);
  ASSERT_EQ(pasteInstances(v, sensors, bank, classes, o, 1, rng), 1);
  ASSERT_EQ(v.origin.size(), v.size());
  std::size_t pasted = 0, kept = 0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (v.origin[i] == VolumePoints::kPasted) {
      ++pasted;
      EXPECT_EQ(instanceOf(v.labels[i]), 0xF000u) << i;
      continue;
    }
    ++kept;
    const std::size_t j = v.origin[i];
    ASSERT_LT(j, before.size());
    EXPECT_EQ(v.labels[i], before.labels[j]) << i;
    for (int k = 0; k < 3; ++k) EXPECT_EQ(v.xyz[3 * i + k], before.xyz[3 * j + k]) << i;
  }
  EXPECT_GT(pasted, 0u);
  EXPECT_LT(kept, before.size());  // the road behind the car was removed
  // An origin that is not one per point is refused by name.
  v.origin.pop_back();
  try {
    pasteInstances(v, sensors, bank, classes, o, 1, rng);
    FAIL() << "accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.where(), "VolumePoints.origin");
  }
}

TEST_F(CopyPasteTest, PastedInstancesNeverOverlap) {
  VolumePoints v;
  addRoad(v, 14.0f, 0.0f);
  VolumeSensors sensors;
  sensors.positions = {kSensor};
  std::mt19937_64 rng(21);
  const int n = pasteInstances(v, sensors, bank, classes, o, 12, rng);
  ASSERT_GE(n, 3);
  // All at 10 m: boxes apart, so no two instances share a point's neighbourhood.
  std::vector<std::vector<std::size_t>> members;
  for (int k = 0; k < n; ++k) members.push_back(withId(v, 0xF000 + static_cast<std::uint32_t>(k)));
  for (int a = 0; a < n; ++a)
    for (int b = a + 1; b < n; ++b)
      for (const auto i : members[a])
        for (const auto j : members[b]) {
          const float d = (Eigen::Map<const Eigen::Vector3f>(&v.xyz[3 * i]) - Eigen::Map<const Eigen::Vector3f>(&v.xyz[3 * j])).norm();
          ASSERT_GT(d, 0.2f) << a << " and " << b;
        }
}

TEST_F(CopyPasteTest, ReturnsBehindAPastedInstanceAreRemovedAndOnlyThose) {
  VolumePoints v;
  addRoad(v, 12.0f, 0.0f);
  addRing(v, 25.0f, 3.0f, kBuilding);
  std::vector<Eigen::Vector3f> walls_before;
  for (std::size_t i = 0; i < v.size(); ++i)
    if (v.labels[i] == kBuilding) walls_before.emplace_back(v.xyz[3 * i], v.xyz[3 * i + 1], v.xyz[3 * i + 2]);
  VolumeSensors sensors;
  sensors.positions = {kSensor};
  std::mt19937_64 rng(11);
  ASSERT_EQ(pasteInstances(v, sensors, bank, classes, o, 1, rng), 1);
  std::vector<Eigen::Vector3f> car, walls;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const Eigen::Vector3f p(v.xyz[3 * i], v.xyz[3 * i + 1], v.xyz[3 * i + 2]);
    if (instanceOf(v.labels[i]) == 0xF000) car.push_back((p - kSensor).normalized());
    if (v.labels[i] == kBuilding) walls.push_back(p);
  }
  ASSERT_FALSE(car.empty());
  Eigen::Vector3f mean = Eigen::Vector3f::Zero();
  for (const auto& c : car) mean += c;
  mean.normalize();
  // Angle from a wall return's line of sight to the nearest car return (1 when far from the car).
  const auto nearest = [&](const Eigen::Vector3f& p) {
    const Eigen::Vector3f d = (p - kSensor).normalized();
    if (d.dot(mean) < std::cos(0.3f)) return 1.0f;
    float best = -1.0f;
    for (const auto& c : car) best = std::max(best, d.dot(c));
    return std::acos(std::clamp(best, -1.0f, 1.0f));
  };
  const std::size_t hidden = walls_before.size() - walls.size();
  EXPECT_GT(hidden, 1000u);
  // What is left is seldom right behind a car return (only across a bin border from one)...
  std::size_t kept_behind = 0;
  for (const auto& p : walls) kept_behind += nearest(p) < 0.0008f;
  // ...and what went was behind it (within a few bins of one of its returns).
  std::size_t removed_far = 0;
  std::size_t w = 0;  // both lists are in volume order
  for (const auto& p : walls_before) {
    const bool kept = w < walls.size() && walls[w] == p;
    if (kept) ++w;
    if (!kept && nearest(p) > 0.02f) ++removed_far;
  }
  EXPECT_EQ(removed_far, 0u);
  std::size_t behind = 0;
  for (const auto& p : walls_before) behind += nearest(p) < 0.0008f;
  EXPECT_GT(behind, 400u);
  EXPECT_LT(kept_behind, behind / 10) << kept_behind << " of " << behind;
}

TEST_F(CopyPasteTest, AnInstanceBehindAFullOccluderLeavesNoPointAndTheOccluderStays) {
  VolumePoints v;
  addRoad(v, 12.0f, 0.0f);
  addRing(v, 5.0f, 2.5f, kFence);
  const std::size_t fence = withId(v, 0).size();
  VolumeSensors sensors;
  sensors.positions = {kSensor};
  std::mt19937_64 rng(2);
  std::size_t fence_before = 0;
  for (const auto l : v.labels) fence_before += l == kFence;
  EXPECT_EQ(pasteInstances(v, sensors, bank, classes, o, 1, rng), 1);
  EXPECT_TRUE(withId(v, 0xF000).empty());
  std::size_t fence_after = 0;
  for (const auto l : v.labels) fence_after += l == kFence;
  EXPECT_EQ(fence_after, fence_before);  // nothing pasted in front of it
  EXPECT_LE(withId(v, 0).size(), fence);
}

TEST_F(CopyPasteTest, NoPlaceWithoutGroundOrWhereSomethingStands) {
  VolumeSensors sensors;
  sensors.positions = {kSensor};
  std::mt19937_64 rng(9);
  VolumePoints empty;
  addRing(empty, 25.0f, 1.0f, kBuilding);  // no ground anywhere
  const auto n = empty.size();
  EXPECT_EQ(pasteInstances(empty, sensors, bank, classes, o, 2, rng), 0);
  EXPECT_EQ(empty.size(), n);
  VolumePoints crowded;
  addRoad(crowded, 15.0f, 0.0f);
  for (float r = 9.0f; r <= 11.5f; r += 0.5f) addRing(crowded, r, 1.2f, kBuilding);  // walls where cars would go
  const auto m = crowded.size();
  EXPECT_EQ(pasteInstances(crowded, sensors, bank, classes, o, 2, rng), 0);
  EXPECT_EQ(crowded.size(), m);
}

}  // namespace
}  // namespace pls4d::model
