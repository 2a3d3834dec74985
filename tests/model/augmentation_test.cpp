#include <algorithm>
#include <numeric>
#include <random>
#include <vector>

#include <Eigen/LU>
#include <gtest/gtest.h>

#include "pls4d/model/augmentation.hpp"

namespace pls4d::model {
namespace {

std::vector<std::size_t> indices(std::size_t n) {
  std::vector<std::size_t> v(n);
  std::iota(v.begin(), v.end(), 0);
  return v;
}

TEST(AugmentationTest, DropoutRemovesUpToTheFractionKeepingOrderAndVaryingPerCrop) {
  std::mt19937_64 rng(7);
  const auto all = indices(10000);
  std::vector<double> kept_share;
  for (int crop = 0; crop < 50; ++crop) {
    const auto kept = dropPoints(all, 0.4, 16, rng);
    EXPECT_TRUE(std::is_sorted(kept.begin(), kept.end()));
    EXPECT_TRUE(std::includes(all.begin(), all.end(), kept.begin(), kept.end()));
    kept_share.push_back(static_cast<double>(kept.size()) / all.size());
  }
  const auto [lo, hi] = std::minmax_element(kept_share.begin(), kept_share.end());
  EXPECT_GE(*lo, 0.55);  // never much more than 40% dropped
  EXPECT_LT(*lo, 0.75);  // some crops lose a lot
  EXPECT_GT(*hi, 0.9);   // and some little
}

TEST(AugmentationTest, DropoutOffOrTooFewPointsKeepsEverything) {
  std::mt19937_64 rng(1);
  EXPECT_EQ(dropPoints(indices(500), 0.0, 16, rng), indices(500));
  EXPECT_EQ(dropPoints(indices(12), 0.9, 16, rng), indices(12));
  for (int i = 0; i < 20; ++i) EXPECT_GE(dropPoints(indices(20), 0.95, 16, rng).size(), 16u);
}

TEST(AugmentationTest, TransformScalesWithinRangeRotatesAboutZAndFlipsX) {
  TrainConfig c;
  c.scale_min = 0.9;
  c.scale_max = 1.1;
  std::mt19937_64 rng(3);
  int flipped = 0;
  for (int i = 0; i < 200; ++i) {
    const Eigen::Matrix3f m = randomTransform(c, rng);
    EXPECT_FLOAT_EQ(m(2, 0), 0.0f);  // z stays z: rotation about z, then a diagonal scale
    EXPECT_FLOAT_EQ(m(2, 1), 0.0f);
    EXPECT_GE(m(2, 2), 0.9f);
    EXPECT_LE(m(2, 2), 1.1f);
    if (m.determinant() < 0) ++flipped;
  }
  EXPECT_GT(flipped, 60);
  EXPECT_LT(flipped, 140);
  c.flip_x = false;
  c.rotate_z = false;
  const Eigen::Matrix3f m = randomTransform(c, rng);
  EXPECT_TRUE(m.isDiagonal());
  EXPECT_GT(m.determinant(), 0.0f);
}

}  // namespace
}  // namespace pls4d::model
