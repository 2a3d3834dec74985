#include "pls4d/volume/grid_subsample.hpp"

#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <tuple>

#include <gtest/gtest.h>

#include "pls4d/core/error.hpp"
#include "pls4d/core/point_cloud.hpp"

namespace pls4d::volume {
namespace {

using Cell = std::tuple<long long, long long, long long>;

Cell cellOf(const float* p, double v) {
  return {static_cast<long long>(std::floor(p[0] / v)), static_cast<long long>(std::floor(p[1] / v)),
          static_cast<long long>(std::floor(p[2] / v))};
}

std::vector<float> randomPoints(std::size_t n, float extent, std::uint32_t seed, float shift = 0.0f) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-extent, extent);
  std::vector<float> xyz(n * 3);
  for (auto& x : xyz) x = u(rng) + shift;
  return xyz;
}

GridResult run(const std::vector<float>& xyz, float voxel, const std::vector<float>* feats = nullptr,
               std::size_t nf = 0, const std::vector<std::uint32_t>* labels = nullptr, int threads = 1) {
  GridInput in;
  in.xyz = xyz.data();
  in.count = xyz.size() / 3;
  if (feats) {
    in.features = feats->data();
    in.num_features = nf;
  }
  if (labels) in.labels = labels->data();
  return gridSubsample(in, voxel, threads);
}

void expectConsistentMaps(const GridResult& g, std::size_t n) {
  ASSERT_EQ(g.point_to_voxel.size(), n);
  ASSERT_EQ(g.members.size(), n);
  ASSERT_EQ(g.offsets.back(), n);
  std::vector<int> seen(n, 0);
  for (std::size_t v = 0; v < g.size(); ++v) {
    ASSERT_LT(g.offsets[v], g.offsets[v + 1]) << "empty voxel " << v;
    for (std::uint32_t j = g.offsets[v]; j < g.offsets[v + 1]; ++j) {
      EXPECT_EQ(g.point_to_voxel[g.members[j]], v);
      if (j > g.offsets[v]) {
        EXPECT_LT(g.members[j - 1], g.members[j]);
      }
      ++seen[g.members[j]];
    }
  }
  for (std::size_t i = 0; i < n; ++i) EXPECT_EQ(seen[i], 1) << "point " << i;
}

TEST(GridSubsampleTest, KeepsOnePointPerVoxelAtTheBarycentre) {
  const auto xyz = randomPoints(20000, 2.0f, 1);
  const float v = 0.25f;
  const GridResult g = run(xyz, v);
  std::map<Cell, std::tuple<double, double, double, int>> expected;
  for (std::size_t i = 0; i < xyz.size() / 3; ++i) {
    auto& e = expected[cellOf(&xyz[3 * i], v)];
    std::get<0>(e) += xyz[3 * i];
    std::get<1>(e) += xyz[3 * i + 1];
    std::get<2>(e) += xyz[3 * i + 2];
    ++std::get<3>(e);
  }
  ASSERT_EQ(g.size(), expected.size());
  for (std::size_t k = 0; k < g.size(); ++k) {
    // The barycentre lies in the voxel of its members.
    const std::uint32_t first = g.members[g.offsets[k]];
    const auto& e = expected.at(cellOf(&xyz[3 * first], v));
    const int cnt = std::get<3>(e);
    EXPECT_EQ(static_cast<int>(g.offsets[k + 1] - g.offsets[k]), cnt);
    EXPECT_NEAR(g.points[3 * k], std::get<0>(e) / cnt, 1e-5);
    EXPECT_NEAR(g.points[3 * k + 1], std::get<1>(e) / cnt, 1e-5);
    EXPECT_NEAR(g.points[3 * k + 2], std::get<2>(e) / cnt, 1e-5);
  }
  expectConsistentMaps(g, xyz.size() / 3);
}

TEST(GridSubsampleTest, AveragesFeaturesPerVoxel) {
  const auto xyz = randomPoints(5000, 1.0f, 2);
  std::vector<float> feats(5000 * 2);
  for (std::size_t i = 0; i < 5000; ++i) {
    feats[2 * i] = xyz[3 * i + 2];  // z as a feature: mean must equal the barycentre's z
    feats[2 * i + 1] = static_cast<float>(i % 4);
  }
  const GridResult g = run(xyz, 0.2f, &feats, 2);
  ASSERT_EQ(g.features.size(), g.size() * 2);
  for (std::size_t k = 0; k < g.size(); ++k) {
    EXPECT_NEAR(g.features[2 * k], g.points[3 * k + 2], 1e-5);
    double mean = 0;
    for (std::uint32_t j = g.offsets[k]; j < g.offsets[k + 1]; ++j) mean += feats[2 * g.members[j] + 1];
    EXPECT_NEAR(g.features[2 * k + 1], mean / (g.offsets[k + 1] - g.offsets[k]), 1e-5);
  }
}

TEST(GridSubsampleTest, VotesTheMajorityLabelWithTiesToTheSmallest) {
  // Voxel A: labels 7, 7, 3; voxel B: 9, 4 (tie -> 4); voxel C: 5.
  const std::vector<float> xyz = {0.1f, 0.1f, 0.1f, 0.2f, 0.2f, 0.2f, 0.3f, 0.3f, 0.3f,
                                  5.1f, 0.1f, 0.1f, 5.2f, 0.2f, 0.2f, 9.5f, 9.5f, 9.5f};
  const std::vector<std::uint32_t> labels = {7, 3, 7, 9, 4, 5};
  const GridResult g = run(xyz, 1.0f, nullptr, 0, &labels);
  ASSERT_EQ(g.size(), 3u);
  EXPECT_EQ(g.labels[g.point_to_voxel[0]], 7u);
  EXPECT_EQ(g.labels[g.point_to_voxel[3]], 4u);
  EXPECT_EQ(g.labels[g.point_to_voxel[5]], 5u);
  // Random data: each voxel's label is one that occurs most often among its members.
  const auto many = randomPoints(20000, 1.0f, 3);
  std::vector<std::uint32_t> ml(20000);
  std::mt19937 rng(4);
  for (auto& l : ml) l = rng() % 3;
  const GridResult h = run(many, 0.3f, nullptr, 0, &ml);
  for (std::size_t k = 0; k < h.size(); ++k) {
    int count[3] = {0, 0, 0};
    for (std::uint32_t j = h.offsets[k]; j < h.offsets[k + 1]; ++j) ++count[ml[h.members[j]]];
    const int best = *std::max_element(count, count + 3);
    EXPECT_EQ(count[h.labels[k]], best);
    for (std::uint32_t l = 0; l < h.labels[k]; ++l) EXPECT_LT(count[l], best);
  }
}

TEST(GridSubsampleTest, NoOverflowForEightyMetresAtSixCentimetresFarFromZero) {
  // A +-80 m scan 10 km from the origin at 0.06 m: ~2.7e3^2 x ... voxels in the box, beyond
  // pcl::VoxelGrid's 2^31. Points on a coarse lattice of 1 m give one voxel each.
  std::vector<float> xyz;
  for (int x = -80; x <= 80; x += 4)
    for (int y = -80; y <= 80; y += 4)
      for (int z = -3; z <= 20; z += 23) {
        xyz.push_back(10000.0f + static_cast<float>(x) + 0.01f);
        xyz.push_back(-10000.0f + static_cast<float>(y) + 0.01f);
        xyz.push_back(static_cast<float>(z) + 0.01f);
      }
  const std::size_t n = xyz.size() / 3;
  const GridResult g = run(xyz, 0.06f);
  EXPECT_EQ(g.size(), n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t v = g.point_to_voxel[i];
    EXPECT_FLOAT_EQ(g.points[3 * v], xyz[3 * i]);
    EXPECT_FLOAT_EQ(g.points[3 * v + 1], xyz[3 * i + 1]);
  }
  expectConsistentMaps(g, n);
}

TEST(GridSubsampleTest, VoxelBordersDoNotDependOnTheBoundingBox) {
  // The same two points fall in the same voxel whatever other points widen the box.
  std::vector<float> a = {0.01f, 0.01f, 0.01f, 0.05f, 0.05f, 0.05f};
  EXPECT_EQ(run(a, 0.06f).size(), 1u);
  a.insert(a.end(), {-0.03f, -0.03f, -0.03f});
  const GridResult g = run(a, 0.06f);
  EXPECT_EQ(g.size(), 2u);
  EXPECT_EQ(g.point_to_voxel[0], g.point_to_voxel[1]);
}

TEST(GridSubsampleTest, ReadsInterleavedPointClouds) {
  PointCloud cloud;
  cloud.push_back(0.1f, 0.1f, 0.1f, 9.0f);
  cloud.push_back(0.3f, 0.3f, 0.3f, 9.0f);
  cloud.push_back(3.0f, 0.0f, 0.0f, 9.0f);
  GridInput in;
  in.xyz = cloud.data();
  in.count = cloud.size();
  in.xyz_stride = PointCloud::kStride;
  const GridResult g = gridSubsample(in, 1.0f);
  ASSERT_EQ(g.size(), 2u);
  EXPECT_FLOAT_EQ(g.points[0], 0.2f);
}

TEST(GridSubsampleTest, EmptyInputGivesEmptyResult) {
  const GridResult g = run({}, 0.06f);
  EXPECT_EQ(g.size(), 0u);
  EXPECT_TRUE(g.point_to_voxel.empty());
}

TEST(GridSubsampleTest, RejectsBadInput) {
  const std::vector<float> ok = {0, 0, 0};
  EXPECT_THROW(run(ok, 0.0f), Error);
  EXPECT_THROW(run(ok, -1.0f), Error);
  EXPECT_THROW(run(ok, std::numeric_limits<float>::quiet_NaN()), Error);
  const std::vector<float> nan = {0, std::numeric_limits<float>::quiet_NaN(), 0};
  EXPECT_THROW(run(nan, 0.06f), Error);
  // Spanning more than 2^21 voxels (125 km at 0.06 m) is refused, not wrapped.
  const std::vector<float> huge = {-1e5f, 0, 0, 1e5f, 0, 0};
  EXPECT_THROW(run(huge, 0.06f), Error);
  GridInput in;
  in.count = 3;
  EXPECT_THROW(gridSubsample(in, 0.06f), Error);
  in.xyz = ok.data();
  in.count = 1;
  in.num_features = 2;
  EXPECT_THROW(gridSubsample(in, 0.06f), Error);
}

// The threads share every pass but the numbering of the voxels: the result is the serial one,
// bit for bit, and a bad point is named as the serial pass names it.
TEST(GridSubsampleTest, ThreadsGiveTheSerialResult) {
  const std::size_t n = 50000;
  const auto xyz = randomPoints(n, 20.0f, 17, 300.0f);
  std::vector<float> feats(n * 2);
  std::vector<std::uint32_t> labels(n);
  std::mt19937 rng(5);
  for (auto& f : feats) f = std::uniform_real_distribution<float>(0.0f, 1.0f)(rng);
  for (auto& l : labels) l = rng() % 5;
  const GridResult serial = run(xyz, 0.5f, &feats, 2, &labels, 1);
  ASSERT_GT(serial.size(), 1000u);
  for (int threads : {2, 3, 8}) {
    const GridResult g = run(xyz, 0.5f, &feats, 2, &labels, threads);
    EXPECT_EQ(g.points, serial.points) << threads << " threads";
    EXPECT_EQ(g.features, serial.features) << threads << " threads";
    EXPECT_EQ(g.labels, serial.labels) << threads << " threads";
    EXPECT_EQ(g.point_to_voxel, serial.point_to_voxel) << threads << " threads";
    EXPECT_EQ(g.offsets, serial.offsets) << threads << " threads";
    EXPECT_EQ(g.members, serial.members) << threads << " threads";
  }
  auto bad = xyz;
  bad[3 * 40000 + 1] = std::numeric_limits<float>::infinity();
  bad[3 * 30000 + 2] = std::numeric_limits<float>::quiet_NaN();
  for (int threads : {1, 2, 8}) {
    try {
      run(bad, 0.5f, nullptr, 0, nullptr, threads);
      ADD_FAILURE() << "no error with " << threads << " threads";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("point 30000 "), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(run(xyz, 0.5f, nullptr, 0, nullptr, 0), Error);
}

}  // namespace
}  // namespace pls4d::volume
