#include "pls4d/model/point_pyramid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <memory>
#include <optional>
#include <nanoflann.hpp>
#include <string>

#include "pls4d/core/error.hpp"
#include "pls4d/volume/grid_subsample.hpp"
#include "cell_grid.hpp"
#include "pls4d/core/parallel_ranges.hpp"

namespace pls4d::model {
namespace {

// nanoflann dataset adaptor over a vector of points.
struct CloudAdaptor {
  const std::vector<Eigen::Vector3f>& pts;
  std::size_t kdtree_get_point_count() const { return pts.size(); }
  float kdtree_get_pt(std::size_t i, std::size_t dim) const { return pts[i][static_cast<Eigen::Index>(dim)]; }
  template <class Box>
  bool kdtree_get_bbox(Box& /*bb*/) const {
    return false;
  }
};
using KdTree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, CloudAdaptor>, CloudAdaptor,
                                                   3, uint32_t>;

// nanoflann result set keeping the `cap` nearest points within a squared radius. Written here
// because nanoflann 1.4.3 offers either all points in the radius (then sort and cut: slower for
// dense clouds) or k nearest without a radius bound; this one prunes with both.
class CappedRadiusResult {
 public:
  CappedRadiusResult(float radius_sq, int cap, uint32_t* indices, float* dists)
      : worst_(radius_sq), cap_(static_cast<std::size_t>(cap)), indices_(indices), dists_(dists) {}
  std::size_t size() const { return count_; }
  bool full() const { return count_ == cap_; }
  float worstDist() const { return worst_; }
  bool addPoint(float dist, uint32_t index) {
    if (dist >= worstDist()) return true;
    std::size_t i = std::min(count_, cap_ - 1);
    while (i > 0 && dists_[i - 1] > dist) {  // insertion keeps nearest first
      dists_[i] = dists_[i - 1];
      indices_[i] = indices_[i - 1];
      --i;
    }
    dists_[i] = dist;
    indices_[i] = index;
    if (count_ < cap_) ++count_;
    if (count_ == cap_) worst_ = dists_[count_ - 1];
    return true;
  }

 private:
  float worst_;  // squared radius until full, then the farthest kept
  std::size_t cap_;
  uint32_t* indices_;
  float* dists_;
  std::size_t count_ = 0;
};

// Row-major [queries x cap] neighbours of each query among the support points, within radius,
// nearest first, padded with support.size().
std::vector<int64_t> radiusNeighbors(const KdTree& tree, std::size_t support_size,
                                     const std::vector<Eigen::Vector3f>& queries, float radius, int cap,
                                     int threads) {
  const auto h = static_cast<std::size_t>(cap);
  std::vector<int64_t> out(queries.size() * h, static_cast<int64_t>(support_size));
  parallelRanges(queries.size(), threads, [&](std::size_t begin, std::size_t end) {
    std::vector<uint32_t> idx(h);
    std::vector<float> dist(h);
    for (std::size_t q = begin; q < end; ++q) {
      CappedRadiusResult result(radius * radius, cap, idx.data(), dist.data());
      tree.findNeighbors(result, queries[q].data(), nanoflann::SearchParams(32, 0.0f, true));
      for (std::size_t k = 0; k < result.size(); ++k) out[q * h + k] = idx[k];
    }
  });
  return out;
}

std::vector<int64_t> nearestNeighbor(const KdTree& tree, const std::vector<Eigen::Vector3f>& queries, int threads) {
  std::vector<int64_t> out(queries.size());
  parallelRanges(queries.size(), threads, [&](std::size_t begin, std::size_t end) {
    for (std::size_t q = begin; q < end; ++q) {
      uint32_t idx = 0;
      float dist = 0.0f;
      tree.knnSearch(queries[q].data(), 1, &idx, &dist);
      out[q] = idx;
    }
  });
  return out;
}

// The search structure of one level, for queries within the level's radius: the cell grid
// (cells that size), or nanoflann's kd-tree when asked for or when the level spans too many cells.
class LevelIndex {
 public:
  LevelIndex(const std::vector<Eigen::Vector3f>& points, float radius, NeighborSearch search, int threads)
      : points_(points), radius_(radius), threads_(threads) {
    if (search == NeighborSearch::kCellGrid) grid_ = detail::CellGrid::build(points, radius, threads);
  }
  // The `cap` nearest of this level's points within its radius, for each query.
  std::vector<int64_t> radius(const std::vector<Eigen::Vector3f>& queries, int cap) {
    if (grid_) return grid_->radiusNeighbors(queries, radius_, cap, threads_);
    return radiusNeighbors(tree(), points_.size(), queries, radius_, cap, threads_);
  }
  // The same for the level's own points.
  std::vector<int64_t> own(int cap) {
    if (grid_) return grid_->selfNeighbors(points_, radius_, cap, threads_);
    return radiusNeighbors(tree(), points_.size(), points_, radius_, cap, threads_);
  }
  // The nearest point of this level to each point of the finer level. With the grid, searched
  // within this level's radius: a finer point lies in a voxel of this level's grid whose
  // barycentre is one of this level's points, so the nearest is within that voxel's diagonal,
  // sqrt(3) grid = 0.69 radius. (Cells of that diagonal instead: 7% faster, not worth a build.)
  std::vector<int64_t> nearest(const std::vector<Eigen::Vector3f>& finer) {
    if (grid_) {
      auto found = grid_->radiusNeighbors(finer, radius_, 1, threads_);
      const auto pad = static_cast<int64_t>(points_.size());
      if (std::find(found.begin(), found.end(), pad) == found.end()) return found;
      // Not the finer level of this one: ask the tree.
    }
    return nearestNeighbor(tree(), finer, threads_);
  }

 private:
  const KdTree& tree() {
    if (!tree_) {
      adaptor_ = std::make_unique<CloudAdaptor>(CloudAdaptor{points_});
      tree_ = std::make_unique<KdTree>(3, *adaptor_, nanoflann::KDTreeSingleIndexAdaptorParams(10));
      tree_->buildIndex();
    }
    return *tree_;
  }
  const std::vector<Eigen::Vector3f>& points_;
  float radius_;
  int threads_;
  std::optional<detail::CellGrid> grid_;
  std::unique_ptr<CloudAdaptor> adaptor_;
  std::unique_ptr<KdTree> tree_;
};

struct Subsampled {
  std::vector<Eigen::Vector3f> points;
  std::vector<int64_t> assignment;
};

// Spreads the low 21 bits of v to every third bit (Morton code of one axis).
uint64_t spreadBits(uint64_t v) {
  v &= 0x1fffff;
  v = (v | v << 32) & 0x1f00000000ffffULL;
  v = (v | v << 16) & 0x1f0000ff0000ffULL;
  v = (v | v << 8) & 0x100f00f00f00f00fULL;
  v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
  v = (v | v << 2) & 0x1249249249249249ULL;
  return v;
}

// The project's one grid subsampler (pls4d::volume, barycentre per voxel), its voxels put in
// spatial order.
Subsampled subsample(const std::vector<Eigen::Vector3f>& points, float grid, int threads) {
  volume::GridInput input;
  input.xyz = points.front().data();  // Vector3f is three packed floats
  input.count = points.size();
  input.xyz_stride = 3;
  const auto result = volume::gridSubsample(input, grid, threads);
  std::vector<Eigen::Vector3f> voxels(result.size());
  for (std::size_t v = 0; v < result.size(); ++v) {
    voxels[v] = Eigen::Vector3f(result.points[3 * v], result.points[3 * v + 1], result.points[3 * v + 2]);
  }
  const auto order = spatialOrder(voxels, grid);
  std::vector<int64_t> rank(order.size());
  Subsampled out;
  out.points.resize(order.size());
  for (std::size_t r = 0; r < order.size(); ++r) {
    out.points[r] = voxels[order[r]];
    rank[order[r]] = static_cast<int64_t>(r);
  }
  out.assignment.resize(result.point_to_voxel.size());
  for (std::size_t i = 0; i < out.assignment.size(); ++i) out.assignment[i] = rank[result.point_to_voxel[i]];
  return out;
}

}  // namespace

std::vector<std::size_t> spatialOrder(const std::vector<Eigen::Vector3f>& points, float cell) {
  if (!(cell > 0.0f) || !std::isfinite(cell)) {
    throw Error(ErrorCode::kInvalidArgument, "spatialOrder: cell", "must be positive, got " + std::to_string(cell));
  }
  // Cells of a grid fixed at the origin, not at the cloud's corner: one far point must not move
  // every other point's cell (it did, and so changed thousands of labels elsewhere).
  constexpr double kHalf = 1 << 20;
  std::vector<std::pair<uint64_t, std::size_t>> keys(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    uint64_t code = 0;
    for (int a = 0; a < 3; ++a) {
      // Clamped to 21 bits (+-2^20 cells): beyond that the order is coarser, never wrong.
      const double c = std::floor(static_cast<double>(points[i][a]) / cell) + kHalf;
      code |= spreadBits(static_cast<uint64_t>(std::clamp(c, 0.0, 2 * kHalf - 1))) << a;
    }
    keys[i] = {code, i};
  }
  // A level subsampled from a level in this order comes in it already (its voxels are numbered
  // by first point, and a cell's code at twice the size is the code at this size >> 3).
  if (!std::is_sorted(keys.begin(), keys.end())) std::sort(keys.begin(), keys.end());
  std::vector<std::size_t> order(points.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = keys[i].second;
  return order;
}

void validatePyramidOptions(const PyramidOptions& o) {
  auto fail = [](const std::string& field, const std::string& msg) {
    throw Error(ErrorCode::kConfig, "PyramidOptions." + field, msg);
  };
  if (!(o.first_grid > 0.0f) || !std::isfinite(o.first_grid)) fail("first_grid", "must be positive");
  if (!(o.conv_radius > 0.0f) || !std::isfinite(o.conv_radius)) fail("conv_radius", "must be positive");
  if (o.max_neighbors.empty()) fail("max_neighbors", "needs at least one level");
  for (std::size_t l = 0; l < o.max_neighbors.size(); ++l) {
    if (o.max_neighbors[l] < 1) fail("max_neighbors[" + std::to_string(l) + "]", "must be >= 1");
  }
  if (o.threads < 1) fail("threads", "must be >= 1");
}

PointPyramid buildPointPyramid(const std::vector<Eigen::Vector3f>& points, const PyramidOptions& options) {
  validatePyramidOptions(options);
  if (points.empty()) throw Error(ErrorCode::kInvalidArgument, "buildPointPyramid: points", "is empty");
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite()) {
      throw Error(ErrorCode::kInvalidArgument, "buildPointPyramid: points[" + std::to_string(i) + "]",
                  "is not finite");
    }
  }
  PointPyramid pyramid;
  const std::size_t num_levels = options.max_neighbors.size();
  pyramid.levels.resize(num_levels);
  float grid = options.first_grid;
  // Levels never move once built (the vector is sized above), so their indexes may refer to them.
  std::vector<std::unique_ptr<LevelIndex>> indexes;
  std::vector<int64_t> parents;  // each point of the level below l: its voxel of level l
  for (std::size_t l = 0; l < num_levels; ++l, grid *= 2.0f) {
    PyramidLevel& level = pyramid.levels[l];
    level.grid = grid;
    level.radius = options.conv_radius * grid;
    level.max_neighbors = options.max_neighbors[l];
    if (l == 0) {
      if (options.subsample_input) {
        auto sample = subsample(points, grid, options.threads);
        level.points = std::move(sample.points);
        pyramid.input_to_level0 = std::move(sample.assignment);
      } else {
        level.points = points;
        pyramid.input_to_level0.resize(points.size());
        for (std::size_t i = 0; i < points.size(); ++i) pyramid.input_to_level0[i] = static_cast<int64_t>(i);
      }
    } else {
      auto sample = subsample(pyramid.levels[l - 1].points, grid, options.threads);
      level.points = std::move(sample.points);
      parents = std::move(sample.assignment);
    }
    indexes.push_back(std::make_unique<LevelIndex>(level.points, level.radius, options.search, options.threads));
    level.neighbors = indexes.back()->own(level.max_neighbors);
    if (l > 0) {
      PyramidLevel& finer = pyramid.levels[l - 1];
      finer.pools = indexes[l - 1]->radius(level.points, finer.max_neighbors);
      finer.upsamples = options.upsample == Upsample::kParent ? std::move(parents) : indexes[l]->nearest(finer.points);
    }
  }
  return pyramid;
}

}  // namespace pls4d::model
