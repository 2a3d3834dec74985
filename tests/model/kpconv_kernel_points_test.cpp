#include <gtest/gtest.h>

#include "pls4d/core/error.hpp"
#include "pls4d/model/kernel_points.hpp"

namespace pls4d::model {
namespace {

TEST(RigidKernelPointsTest, PutsFirstPointAtCentreAndOthersOnSphere) {
  const float radius = 0.1f;
  const auto points = rigidKernelPoints(15, radius, 7);
  ASSERT_EQ(points.size(), 15u);
  EXPECT_FLOAT_EQ(points[0].norm(), 0.0f);
  for (std::size_t i = 1; i < points.size(); ++i) EXPECT_NEAR(points[i].norm(), radius, 1e-6f);
}

TEST(RigidKernelPointsTest, IsDeterministicPerSeed) {
  const auto a = rigidKernelPoints(15, 1.0f, 3);
  const auto b = rigidKernelPoints(15, 1.0f, 3);
  const auto c = rigidKernelPoints(15, 1.0f, 4);
  ASSERT_EQ(a.size(), b.size());
  float diff_other_seed = 0.0f;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i], b[i]);
    diff_other_seed += (a[i] - c[i]).norm();
  }
  EXPECT_GT(diff_other_seed, 1e-3f);
}

TEST(RigidKernelPointsTest, SpreadsPointsEvenly) {
  // Evenly spread: no two sphere points much closer than the ideal spacing of 14 points.
  const auto points = rigidKernelPoints(15, 1.0f, 1);
  float closest = 10.0f;
  for (std::size_t i = 1; i < points.size(); ++i) {
    for (std::size_t j = i + 1; j < points.size(); ++j) closest = std::min(closest, (points[i] - points[j]).norm());
  }
  EXPECT_GT(closest, 0.7f);  // ideal spacing for 14 points on the unit sphere is about 0.95
}

TEST(RigidKernelPointsTest, RejectsBadCountAndRadius) {
  EXPECT_THROW(rigidKernelPoints(0, 1.0f), Error);
  EXPECT_THROW(rigidKernelPoints(15, 0.0f), Error);
  EXPECT_THROW(rigidKernelPoints(15, -1.0f), Error);
  EXPECT_EQ(rigidKernelPoints(1, 1.0f).size(), 1u);
}

}  // namespace
}  // namespace pls4d::model
