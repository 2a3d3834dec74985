#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "cell_grid.hpp"
#include "pls4d/core/error.hpp"
#include "pls4d/model/point_pyramid.hpp"

namespace pls4d::model {
namespace {

// A ground plane, a wall and a bush of random points: surfaces and a volume, as in a real scan.
std::vector<Eigen::Vector3f> cloud(std::size_t count, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-5.0f, 5.0f);
  std::vector<Eigen::Vector3f> pts;
  for (std::size_t i = 0; i < count; ++i) {
    if (i % 3 == 0) pts.emplace_back(u(rng), u(rng), 0.02f * u(rng));
    else if (i % 3 == 1) pts.emplace_back(u(rng), 3.0f + 0.01f * u(rng), 1.0f + 0.3f * u(rng));
    else pts.emplace_back(-2.0f + 0.2f * u(rng), 1.0f + 0.2f * u(rng), 0.2f * u(rng) + 1.0f);
  }
  return pts;
}

// Brute force: the cap nearest within radius, by (distance, index), padded with support size.
std::vector<int64_t> bruteForce(const std::vector<Eigen::Vector3f>& support, const std::vector<Eigen::Vector3f>& queries,
                                float radius, int cap) {
  std::vector<int64_t> out(queries.size() * static_cast<std::size_t>(cap), static_cast<int64_t>(support.size()));
  for (std::size_t q = 0; q < queries.size(); ++q) {
    std::vector<std::pair<float, int64_t>> hits;
    for (std::size_t s = 0; s < support.size(); ++s) {
      const float d = (support[s] - queries[q]).squaredNorm();
      if (d < radius * radius) hits.emplace_back(d, static_cast<int64_t>(s));
    }
    std::sort(hits.begin(), hits.end());
    for (std::size_t k = 0; k < std::min<std::size_t>(hits.size(), static_cast<std::size_t>(cap)); ++k) {
      out[q * static_cast<std::size_t>(cap) + k] = hits[k].second;
    }
  }
  return out;
}

TEST(CellGridTest, FindsWhatBruteForceFindsIncludingTiesByIndex) {
  auto support = cloud(3000, 1);
  // Exact duplicates and mirror images make equal distances, which must go by index.
  for (int i = 0; i < 50; ++i) support.push_back(support[static_cast<std::size_t>(i)]);
  const auto queries = cloud(700, 2);
  for (const float radius : {0.15f, 0.4f, 1.1f}) {
    const auto grid = detail::CellGrid::build(support, radius);
    ASSERT_TRUE(grid.has_value());
    for (const int cap : {1, 5, 16}) {
      for (const int threads : {1, 2}) {
        EXPECT_EQ(grid->radiusNeighbors(queries, radius, cap, threads), bruteForce(support, queries, radius, cap))
            << "radius " << radius << " cap " << cap << " threads " << threads;
      }
      EXPECT_EQ(grid->selfNeighbors(support, radius, cap, 2), bruteForce(support, support, radius, cap));
    }
  }
}

// The AVX-512 loop (distances 16 at a time, hits ranked by counting, a sort past 256 hits) gives
// the portable loop's rows exactly, ties included: a dense ball puts hundreds of hits in one
// query's radius, and caps up to 40 rank more than one register of hits.
TEST(CellGridTest, TheVectorLoopGivesThePortableRows) {
  auto support = cloud(4000, 7);
  std::mt19937 rng(8);
  std::normal_distribution<float> ball(0.0f, 0.05f);
  for (int i = 0; i < 600; ++i) support.emplace_back(1.0f + ball(rng), 1.0f + ball(rng), 1.0f + ball(rng));
  for (int i = 0; i < 40; ++i) support.push_back(support[static_cast<std::size_t>(i)]);
  auto queries = cloud(800, 9);
  queries.insert(queries.end(), support.end() - 200, support.end());
  for (const float radius : {0.2f, 0.5f}) {
    using Kernel = detail::CellGrid::Kernel;
    const auto fast = detail::CellGrid::build(support, radius, 2, Kernel::kFastest);
    const auto portable = detail::CellGrid::build(support, radius, 2, Kernel::kPortable);
    ASSERT_TRUE(fast.has_value() && portable.has_value());
    if (!fast->vectorised()) {
      GTEST_SKIP() << "this CPU has no AVX-512: both searches run the portable loop";
    }
    EXPECT_FALSE(portable->vectorised());
    for (const int cap : {1, 5, 16, 40}) {
      EXPECT_EQ(fast->radiusNeighbors(queries, radius, cap, 2), portable->radiusNeighbors(queries, radius, cap, 2))
          << "radius " << radius << " cap " << cap;
      EXPECT_EQ(fast->selfNeighbors(support, radius, cap, 2), portable->selfNeighbors(support, radius, cap, 2))
          << "radius " << radius << " cap " << cap;
    }
    EXPECT_EQ(fast->radiusNeighbors(queries, radius, 16, 1), bruteForce(support, queries, radius, 16));
  }
}

// The cell sort puts (key, index) pairs in std::sort's order: keys in a small box (the radix
// path: one, two and three digits of rank), keys spread over the whole field width (the
// comparison fallback), repeated keys (ties by index) and outside keys (last).
TEST(CellGridTest, TheCellSortOrdersAsStdSort) {
  std::mt19937_64 rng(21);
  const uint64_t outside = ~uint64_t{0};
  for (const uint64_t span : {uint64_t{1}, uint64_t{3}, uint64_t{12}, uint64_t{100}, uint64_t{2000}, uint64_t{1} << 21}) {
    SCOPED_TRACE("cells per axis " + std::to_string(span));
    std::uniform_int_distribution<uint64_t> field(0, span - 1);
    const uint64_t base = span < (uint64_t{1} << 20) ? 5000 : 0;
    std::vector<std::pair<uint64_t, uint32_t>> keyed(5000);
    for (uint32_t i = 0; i < keyed.size(); ++i) {
      const uint64_t key = ((base + field(rng)) << 42) | ((base + field(rng)) << 21) | (base + field(rng));
      keyed[i] = {i % 17 == 0 ? outside : (i % 5 == 0 && i > 0 ? keyed[i - 1].first : key), i};
    }
    auto expected = keyed;
    std::sort(expected.begin(), expected.end());
    detail::sortKeyed(keyed);
    EXPECT_EQ(keyed, expected);
  }
  std::vector<std::pair<uint64_t, uint32_t>> none = {{outside, 0}, {outside, 1}};
  detail::sortKeyed(none);
  EXPECT_EQ(none[1].second, 1u);
}

TEST(CellGridTest, QueriesFarFromEverySupportPointGetOnlyPadding) {
  const auto support = cloud(500, 3);
  const auto grid = detail::CellGrid::build(support, 0.5f);
  ASSERT_TRUE(grid.has_value());
  const std::vector<Eigen::Vector3f> far = {{1e6f, 0.0f, 0.0f}, {-1e9f, 5.0f, 1.0f}, {0.0f, 0.0f, 3e7f}, {6.0f, 6.0f, 6.0f}};
  const auto out = grid->radiusNeighbors(far, 0.5f, 4, 1);
  EXPECT_EQ(out, std::vector<int64_t>(far.size() * 4, static_cast<int64_t>(support.size())));
}

TEST(CellGridTest, ASupportSpanningTooManyCellsIsLeftToTheKdTree) {
  std::vector<Eigen::Vector3f> support = cloud(200, 4);
  support.emplace_back(4e6f, 0.0f, 0.0f);  // 4000 km at 0.5 m cells: more than 2^21 cells
  EXPECT_FALSE(detail::CellGrid::build(support, 0.5f).has_value());
  EXPECT_THROW(detail::CellGrid::build(cloud(10, 5), 0.5f)->selfNeighbors(support, 0.5f, 2, 1), Error);
}

bool sameSets(std::vector<int64_t> a, std::vector<int64_t> b, std::size_t width) {
  for (std::size_t r = 0; r * width < a.size(); ++r) {
    const auto at = static_cast<std::ptrdiff_t>(r * width), to = static_cast<std::ptrdiff_t>((r + 1) * width);
    std::sort(a.begin() + at, a.begin() + to);
    std::sort(b.begin() + at, b.begin() + to);
  }
  return a == b;
}

void expectSamePyramids(const std::vector<Eigen::Vector3f>& pts, PyramidOptions options) {
  options.search = NeighborSearch::kCellGrid;
  const auto a = buildPointPyramid(pts, options);
  options.search = NeighborSearch::kKdTree;
  const auto b = buildPointPyramid(pts, options);
  ASSERT_EQ(a.levels.size(), b.levels.size());
  for (std::size_t l = 0; l < a.levels.size(); ++l) {
    const auto h = static_cast<std::size_t>(a.levels[l].max_neighbors);
    ASSERT_EQ(a.levels[l].points, b.levels[l].points);
    EXPECT_TRUE(sameSets(a.levels[l].neighbors, b.levels[l].neighbors, h)) << "level " << l;
    EXPECT_TRUE(sameSets(a.levels[l].pools, b.levels[l].pools, h)) << "level " << l;
    EXPECT_EQ(a.levels[l].upsamples, b.levels[l].upsamples) << "level " << l;
  }
}

// The pyramid's two searches agree: the same neighbour set in every row (the kd-tree orders
// exactly equal distances by its traversal, the grid by index) and the same nearest coarser
// point, also with one point 100 km away, and where the level spans too many cells for the grid
// (one level of given points: then it is the kd-tree's answer).
TEST(CellGridTest, PyramidNeighboursMatchTheKdTrees) {
  PyramidOptions options;
  options.first_grid = 0.1f;
  options.max_neighbors = {16, 12, 8};
  auto pts = cloud(8000, 6);
  expectSamePyramids(pts, options);
  pts.emplace_back(1e5f, 0.0f, 0.0f);
  expectSamePyramids(pts, options);
  pts.emplace_back(-1e6f, 0.0f, 0.0f);
  options.max_neighbors = {16};
  options.subsample_input = false;
  expectSamePyramids(pts, options);
}

}  // namespace
}  // namespace pls4d::model
