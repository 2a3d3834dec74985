#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "pls4d/core/error.hpp"
#include "pls4d/model/point_pyramid.hpp"

namespace pls4d::model {
namespace {

// A seeded ground plane plus a box-shaped object, a few thousand points.
std::vector<Eigen::Vector3f> scene(std::size_t count, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-4.0f, 4.0f);
  std::vector<Eigen::Vector3f> pts;
  for (std::size_t i = 0; i < count; ++i) {
    if (i % 4 == 0) {
      pts.emplace_back(1.0f + 0.1f * u(rng), 1.0f + 0.1f * u(rng), 1.0f + 0.2f * u(rng));
    } else {
      pts.emplace_back(u(rng), u(rng), 0.01f * u(rng));
    }
  }
  return pts;
}

PyramidOptions smallOptions() {
  PyramidOptions o;
  o.first_grid = 0.1f;
  o.max_neighbors = {16, 16, 12, 8};
  return o;
}

float dist(const Eigen::Vector3f& a, const Eigen::Vector3f& b) { return (a - b).norm(); }

TEST(PointPyramidTest, LevelSizesDecreaseAndGridsDouble) {
  const auto pyramid = buildPointPyramid(scene(8000, 1), smallOptions());
  ASSERT_EQ(pyramid.levels.size(), 4u);
  for (std::size_t l = 1; l < pyramid.levels.size(); ++l) {
    EXPECT_LT(pyramid.levels[l].size(), pyramid.levels[l - 1].size());
    EXPECT_FLOAT_EQ(pyramid.levels[l].grid, 2.0f * pyramid.levels[l - 1].grid);
    EXPECT_FLOAT_EQ(pyramid.levels[l].radius, 2.5f * pyramid.levels[l].grid);
  }
}

TEST(PointPyramidTest, KeepsOnePointPerVoxelAtLevelZero) {
  const auto pts = scene(5000, 2);
  const auto pyramid = buildPointPyramid(pts, smallOptions());
  const auto& level0 = pyramid.levels[0];
  ASSERT_EQ(pyramid.input_to_level0.size(), pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const auto v = pyramid.input_to_level0[i];
    ASSERT_GE(v, 0);
    ASSERT_LT(v, static_cast<int64_t>(level0.size()));
    // Same voxel as its barycentre.
    for (int a = 0; a < 3; ++a) {
      const double inv = 1.0 / level0.grid;
      EXPECT_EQ(std::floor(pts[i][a] * inv), std::floor(level0.points[v][a] * inv));
    }
  }
}

TEST(PointPyramidTest, NeighboursLieWithinRadiusNearestFirstAndPadWithShadow) {
  const auto pyramid = buildPointPyramid(scene(6000, 3), smallOptions());
  bool saw_shadow = false;
  for (const auto& level : pyramid.levels) {
    const auto n = static_cast<int64_t>(level.size());
    const auto h = static_cast<std::size_t>(level.max_neighbors);
    ASSERT_EQ(level.neighbors.size(), level.size() * h);
    for (std::size_t q = 0; q < level.size(); ++q) {
      EXPECT_EQ(level.neighbors[q * h], static_cast<int64_t>(q));  // itself, at distance 0
      float previous = 0.0f;
      bool padded = false;
      for (std::size_t j = 0; j < h; ++j) {
        const int64_t s = level.neighbors[q * h + j];
        ASSERT_GE(s, 0);
        ASSERT_LE(s, n);
        if (s == n) {
          padded = saw_shadow = true;
          continue;
        }
        EXPECT_FALSE(padded) << "real neighbour after the shadow padding";
        const float d = dist(level.points[q], level.points[s]);
        EXPECT_LE(d, level.radius * 1.0001f);
        EXPECT_GE(d, previous - 1e-6f);
        previous = d;
      }
    }
  }
  EXPECT_TRUE(saw_shadow);
}

TEST(PointPyramidTest, NeighbourCapKeepsTheNearest) {
  auto options = smallOptions();
  const auto pts = scene(3000, 4);
  const auto pyramid = buildPointPyramid(pts, options);
  const auto& level = pyramid.levels[0];
  const auto h = static_cast<std::size_t>(level.max_neighbors);
  // Brute force: a point not among the kept ones is never nearer than the farthest kept one.
  for (std::size_t q = 0; q < level.size(); q += 37) {
    float farthest = 0.0f;
    std::vector<bool> kept(level.size(), false);
    std::size_t count = 0;
    for (std::size_t j = 0; j < h; ++j) {
      const int64_t s = level.neighbors[q * h + j];
      if (s == static_cast<int64_t>(level.size())) break;
      kept[s] = true;
      ++count;
      farthest = std::max(farthest, dist(level.points[q], level.points[s]));
    }
    for (std::size_t s = 0; s < level.size(); ++s) {
      const float d = dist(level.points[q], level.points[s]);
      if (!kept[s] && d <= level.radius * 0.9999f) {
        EXPECT_EQ(count, h) << "a point within the radius was dropped while the row had room";
        EXPECT_GE(d, farthest * 0.9999f);
      }
    }
  }
}

TEST(PointPyramidTest, PoolingIndicesPointIntoFinerLevelWithinItsRadius) {
  const auto pyramid = buildPointPyramid(scene(6000, 5), smallOptions());
  for (std::size_t l = 0; l + 1 < pyramid.levels.size(); ++l) {
    const auto& fine = pyramid.levels[l];
    const auto& coarse = pyramid.levels[l + 1];
    const auto h = static_cast<std::size_t>(fine.max_neighbors);
    ASSERT_EQ(fine.pools.size(), coarse.size() * h);
    for (std::size_t q = 0; q < coarse.size(); ++q) {
      ASSERT_NE(fine.pools[q * h], static_cast<int64_t>(fine.size())) << "a coarse point pools nothing";
      for (std::size_t j = 0; j < h; ++j) {
        const int64_t s = fine.pools[q * h + j];
        ASSERT_GE(s, 0);
        ASSERT_LE(s, static_cast<int64_t>(fine.size()));
        if (s < static_cast<int64_t>(fine.size())) {
          EXPECT_LE(dist(coarse.points[q], fine.points[s]), fine.radius * 1.0001f);
        }
      }
    }
  }
  EXPECT_TRUE(pyramid.levels.back().pools.empty());
}

TEST(PointPyramidTest, UpsamplingIndicesAreTheNearestCoarserPoint) {
  const auto pyramid = buildPointPyramid(scene(4000, 6), smallOptions());
  for (std::size_t l = 0; l + 1 < pyramid.levels.size(); ++l) {
    const auto& fine = pyramid.levels[l];
    const auto& coarse = pyramid.levels[l + 1];
    ASSERT_EQ(fine.upsamples.size(), fine.size());
    for (std::size_t q = 0; q < fine.size(); q += 7) {
      const int64_t u = fine.upsamples[q];
      ASSERT_GE(u, 0);
      ASSERT_LT(u, static_cast<int64_t>(coarse.size()));
      float best = std::numeric_limits<float>::max();
      for (const auto& p : coarse.points) best = std::min(best, dist(fine.points[q], p));
      EXPECT_NEAR(dist(fine.points[q], coarse.points[u]), best, 1e-6f);
    }
  }
  EXPECT_TRUE(pyramid.levels.back().upsamples.empty());
}

// Parent upsampling: each point takes the coarser voxel it fell into, whose point is the
// barycentre of the points that take it; everything else is the pyramid of nearest upsampling.
TEST(PointPyramidTest, ParentUpsamplingTakesTheCoarserVoxelEachPointFellInto) {
  auto options = smallOptions();
  const auto nearest = buildPointPyramid(scene(4000, 6), options);
  options.upsample = Upsample::kParent;
  const auto parent = buildPointPyramid(scene(4000, 6), options);
  ASSERT_EQ(parent.levels.size(), nearest.levels.size());
  std::size_t differ = 0;
  for (std::size_t l = 0; l < parent.levels.size(); ++l) {
    EXPECT_EQ(parent.levels[l].points, nearest.levels[l].points) << l;
    EXPECT_EQ(parent.levels[l].neighbors, nearest.levels[l].neighbors) << l;
    EXPECT_EQ(parent.levels[l].pools, nearest.levels[l].pools) << l;
  }
  for (std::size_t l = 0; l + 1 < parent.levels.size(); ++l) {
    const auto& fine = parent.levels[l];
    const auto& coarse = parent.levels[l + 1];
    ASSERT_EQ(fine.upsamples.size(), fine.size());
    std::vector<Eigen::Vector3d> sum(coarse.size(), Eigen::Vector3d::Zero());
    std::vector<int> members(coarse.size(), 0);
    for (std::size_t q = 0; q < fine.size(); ++q) {
      const int64_t u = fine.upsamples[q];
      ASSERT_GE(u, 0);
      ASSERT_LT(u, static_cast<int64_t>(coarse.size()));
      sum[static_cast<std::size_t>(u)] += fine.points[q].cast<double>();
      ++members[static_cast<std::size_t>(u)];
      // The same voxel of the coarser grid (a barycentre lies inside its voxel).
      for (int a = 0; a < 3; ++a) {
        const double g = coarse.grid;
        EXPECT_EQ(std::floor(static_cast<double>(fine.points[q][a]) / g),
                  std::floor(static_cast<double>(coarse.points[static_cast<std::size_t>(u)][a]) / g))
            << "level " << l << ", point " << q;
      }
      differ += u != nearest.levels[l].upsamples[q] ? 1 : 0;
    }
    for (std::size_t c = 0; c < coarse.size(); ++c) {
      ASSERT_GT(members[c], 0) << "level " << l + 1 << ", point " << c << " is no point's parent";
      EXPECT_LT((sum[c] / members[c] - coarse.points[c].cast<double>()).norm(), 1e-5) << c;
    }
  }
  EXPECT_GT(differ, 0u);  // somewhere another voxel's barycentre is nearer
  EXPECT_TRUE(parent.levels.back().upsamples.empty());
}

TEST(PointPyramidTest, KeepsPresubsampledInputAsGiven) {
  auto options = smallOptions();
  options.subsample_input = false;
  const auto pts = scene(2000, 7);
  const auto pyramid = buildPointPyramid(pts, options);
  ASSERT_EQ(pyramid.levels[0].points.size(), pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    EXPECT_EQ(pyramid.levels[0].points[i], pts[i]);
    EXPECT_EQ(pyramid.input_to_level0[i], static_cast<int64_t>(i));
  }
}

TEST(PointPyramidTest, GivesTheSameResultWithOneAndTwoThreads) {
  auto options = smallOptions();
  const auto pts = scene(6000, 8);
  options.threads = 1;
  const auto a = buildPointPyramid(pts, options);
  options.threads = 2;
  const auto b = buildPointPyramid(pts, options);
  for (std::size_t l = 0; l < a.levels.size(); ++l) {
    EXPECT_EQ(a.levels[l].neighbors, b.levels[l].neighbors);
    EXPECT_EQ(a.levels[l].pools, b.levels[l].pools);
    EXPECT_EQ(a.levels[l].upsamples, b.levels[l].upsamples);
  }
}

double meanStep(const std::vector<Eigen::Vector3f>& pts, const std::vector<std::size_t>& order) {
  double sum = 0.0;
  for (std::size_t i = 1; i < order.size(); ++i) sum += (pts[order[i]] - pts[order[i - 1]]).norm();
  return sum / static_cast<double>(order.size() - 1);
}

TEST(SpatialOrderTest, IsAPermutationThatKeepsNeighboursClose) {
  std::mt19937 rng(4);
  std::uniform_real_distribution<float> u(0.0f, 10.0f);
  std::vector<Eigen::Vector3f> pts(20000);
  for (auto& p : pts) p = Eigen::Vector3f(u(rng), u(rng), u(rng));
  const auto order = spatialOrder(pts, 0.1f);
  ASSERT_EQ(order.size(), pts.size());
  std::vector<bool> seen(pts.size(), false);
  for (const auto i : order) {
    ASSERT_LT(i, pts.size());
    ASSERT_FALSE(seen[i]);
    seen[i] = true;
  }
  std::vector<std::size_t> identity(pts.size());
  for (std::size_t i = 0; i < identity.size(); ++i) identity[i] = i;
  // Random order: consecutive points are ~5 m apart; along the curve mostly within a few cells.
  EXPECT_LT(meanStep(pts, order), 0.1 * meanStep(pts, identity));
  EXPECT_EQ(spatialOrder(pts, 0.1f), order);  // deterministic
  EXPECT_THROW(spatialOrder(pts, 0.0f), Error);
  EXPECT_TRUE(spatialOrder({}, 0.1f).empty());
}

TEST(SpatialOrderTest, PyramidLevelsComeInSpatialOrder) {
  const auto pyramid = buildPointPyramid(scene(8000, 6), smallOptions());
  for (const auto& level : pyramid.levels) {
    const auto order = spatialOrder(level.points, level.grid);
    for (std::size_t i = 0; i < order.size(); ++i) ASSERT_EQ(order[i], i) << "grid " << level.grid;
  }
}

TEST(PointPyramidTest, RejectsBadOptionsAndInput) {
  const auto pts = scene(100, 9);
  auto bad = smallOptions();
  bad.first_grid = 0.0f;
  EXPECT_THROW(buildPointPyramid(pts, bad), Error);
  bad = smallOptions();
  bad.conv_radius = -1.0f;
  EXPECT_THROW(buildPointPyramid(pts, bad), Error);
  bad = smallOptions();
  bad.max_neighbors = {};
  EXPECT_THROW(buildPointPyramid(pts, bad), Error);
  bad = smallOptions();
  bad.max_neighbors = {8, 0};
  EXPECT_THROW(buildPointPyramid(pts, bad), Error);
  bad = smallOptions();
  bad.threads = 0;
  EXPECT_THROW(buildPointPyramid(pts, bad), Error);
  EXPECT_THROW(buildPointPyramid({}, smallOptions()), Error);
  auto nan_pts = pts;
  nan_pts[3].x() = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(buildPointPyramid(nan_pts, smallOptions()), Error);
}

}  // namespace
}  // namespace pls4d::model
