#include "pls4d/model/scene_mix.hpp"

#include <cmath>
#include <set>

#include <gtest/gtest.h>

#include "pls4d/core/error.hpp"

namespace pls4d::model {
namespace {

constexpr float kPi = 3.14159265358979323846f;

// `count` voxels on a ring of `radius` about `centre`, feature column 0 = `marker`, column 1 =
// the voxel's index; every third voxel of instance 1 + index / 3 (class 1), the rest class 9.
VoxelRows ring(const Eigen::Vector3f& centre, float radius, std::size_t count, float marker) {
  VoxelRows r;
  r.num_features = 2;
  for (std::size_t i = 0; i < count; ++i) {
    const float a = 2.0f * kPi * static_cast<float>(i) / static_cast<float>(count) - kPi + 0.01f;
    r.points.insert(r.points.end(), {centre.x() + radius * std::cos(a), centre.y() + radius * std::sin(a), centre.z() - 1.7f});
    r.features.insert(r.features.end(), {marker, static_cast<float>(i)});
    const bool thing = i % 3 == 0;
    r.learning.push_back(thing ? 1 : 9);
    r.instance.push_back(thing ? static_cast<std::int64_t>(1 + i / 3) : 0);
  }
  return r;
}

TEST(SceneMixTest, ASectorWrapsPastPi) {
  const AzimuthSector s{3.0f, 1.0f};  // [3.0, 4.0): past pi it goes on at -pi
  EXPECT_TRUE(s.contains(3.1f));
  EXPECT_TRUE(s.contains(-3.1f));            // 3.18 rad
  EXPECT_TRUE(s.contains(4.0f - 2 * kPi - 0.01f));
  EXPECT_FALSE(s.contains(2.9f));
  EXPECT_FALSE(s.contains(-2.0f));
  EXPECT_TRUE((AzimuthSector{0.0f, 2 * kPi}).contains(-1.0f));  // the whole circle
}

TEST(SceneMixTest, RandomSectorsStayWithinTheWidths) {
  std::mt19937_64 rng(3);
  for (int k = 0; k < 200; ++k) {
    const auto s = randomSector(kPi / 2, kPi, rng);
    EXPECT_GE(s.width, kPi / 2);
    EXPECT_LE(s.width, kPi);
    EXPECT_GE(s.begin, -kPi);
    EXPECT_LE(s.begin, kPi);
  }
}

// Inside the sector every voxel is the other scene's, moved onto this one's sensor; outside, this
// scene's as they were. The other scene's objects get ids of their own.
TEST(SceneMixTest, TheSectorComesFromTheOtherSceneMovedOntoThisSensor) {
  const Eigen::Vector3f sensor(5.0f, -2.0f, 1.7f), other_sensor(100.0f, 40.0f, 1.0f);
  VoxelRows into = ring(sensor, 10.0f, 360, 1.0f);
  const VoxelRows from = ring(other_sensor, 12.0f, 180, 2.0f);
  // The other scene's sensor onto this one's, its heading turned by 90 degrees.
  Eigen::Isometry3f to_into = Eigen::Isometry3f::Identity();
  to_into.linear() = Eigen::AngleAxisf(kPi / 2, Eigen::Vector3f::UnitZ()).toRotationMatrix();
  to_into.translation() = sensor - to_into.linear() * other_sensor;
  const AzimuthSector sector{2.5f, kPi / 2};  // wraps past pi
  std::int64_t largest = 0;
  for (const auto id : into.instance) largest = std::max(largest, id);
  const VoxelRows before = into;
  swapSector(into, sensor, from, to_into, sector);

  ASSERT_EQ(into.points.size(), 3 * into.size());
  ASSERT_EQ(into.features.size(), 2 * into.size());
  ASSERT_EQ(into.instance.size(), into.size());
  std::size_t kept = 0, taken = 0;
  std::set<std::size_t> kept_rows;
  for (std::size_t i = 0; i < into.size(); ++i) {
    const Eigen::Vector3f p = Eigen::Map<const Eigen::Vector3f>(&into.points[3 * i]);
    const bool inside = sector.contains(std::atan2(p.y() - sensor.y(), p.x() - sensor.x()));
    const auto row = static_cast<std::size_t>(into.features[2 * i + 1]);
    if (into.features[2 * i] == 1.0f) {
      ++kept;
      EXPECT_FALSE(inside) << i;
      kept_rows.insert(row);
      EXPECT_TRUE(p.isApprox(Eigen::Map<const Eigen::Vector3f>(&before.points[3 * row]))) << i;
      EXPECT_EQ(into.instance[i], before.instance[row]);
      EXPECT_EQ(into.learning[i], before.learning[row]);
    } else {
      ++taken;
      EXPECT_TRUE(inside) << i;
      EXPECT_NEAR((p - sensor).head<2>().norm(), 12.0f, 1e-3f);  // the other ring, about this sensor
      EXPECT_NEAR(p.z(), sensor.z() - 1.7f, 1e-3f);                // its ground below this sensor
      EXPECT_TRUE(p.isApprox(to_into * Eigen::Map<const Eigen::Vector3f>(&from.points[3 * row]), 1e-5f)) << i;
      EXPECT_EQ(into.learning[i], from.learning[row]);
      EXPECT_EQ(into.instance[i], from.instance[row] > 0 ? from.instance[row] + largest : 0);
    }
  }
  // A quarter of each ring, within a voxel of the borders.
  EXPECT_NEAR(static_cast<double>(kept), 270.0, 2.0);
  EXPECT_NEAR(static_cast<double>(taken), 45.0, 2.0);
  EXPECT_EQ(kept_rows.size(), kept);  // none twice
  // This scene's voxels outside the sector are all still there.
  std::size_t outside_before = 0;
  for (std::size_t i = 0; i < before.size(); ++i) {
    const Eigen::Vector3f p = Eigen::Map<const Eigen::Vector3f>(&before.points[3 * i]);
    outside_before += sector.contains(std::atan2(p.y() - sensor.y(), p.x() - sensor.x())) ? 0 : 1;
  }
  EXPECT_EQ(kept, outside_before);
}

TEST(SceneMixTest, ScenesOfOtherFeatureWidthsAreAMismatch) {
  VoxelRows into = ring(Eigen::Vector3f::Zero(), 10.0f, 36, 1.0f);
  VoxelRows from = ring(Eigen::Vector3f::Zero(), 10.0f, 36, 2.0f);
  from.num_features = 3;
  try {
    swapSector(into, Eigen::Vector3f::Zero(), from, Eigen::Isometry3f::Identity(), AzimuthSector{0.0f, 1.0f});
    FAIL() << "features of another width were mixed";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kMismatch);
    EXPECT_NE(std::string(e.what()).find("features"), std::string::npos) << e.what();
  }
  EXPECT_EQ(into.size(), 36u);  // untouched
}

}  // namespace
}  // namespace pls4d::model
