#pragma once
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace pls4d::model {

// How the KPConv point pyramid is built (paper Sec. 3.1, reference KPFCNN). The network fills
// this from its architecture YAML (config/model/*.yaml: first_grid, conv_radius, max_neighbors),
// which is the single source of the values; the defaults are the reference configuration.
// How radius neighbours are found: a grid of cells as large as the radius (fast on pyramid
// levels), or nanoflann's kd-tree (the earlier method, kept for comparison, bench_pyramid). Both
// give the same neighbours, up to the order of points at exactly equal distances.
enum class NeighborSearch { kCellGrid, kKdTree };
// What a point of a finer level takes in nearest upsampling: the nearest point of the next level
// (the reference's KPConv), or that of the next level's voxel it fell into, its parent, which the
// subsampling already knows (no search; the nearest is another voxel's barycentre for some points).
enum class Upsample { kNearest, kParent };

struct PyramidOptions {
  float first_grid = 0.06f;   // m, grid of level 0; level l uses first_grid * 2^l
  float conv_radius = 2.5f;   // neighbourhood radius in units of the level's grid
  // Neighbour cap H per level (the nearest H are kept); its size is the number of levels.
  std::vector<int> max_neighbors = {40, 40, 40, 40, 40};
  // true: level 0 = grid subsampling of the input at first_grid; false: the input points already
  // are the level-0 voxels (e.g. the 4D volume was subsampled jointly) and are kept as given.
  bool subsample_input = true;
  int threads = 2;            // threads for the neighbour queries
  NeighborSearch search = NeighborSearch::kCellGrid;
  Upsample upsample = Upsample::kNearest;
};

// One level. Index arrays are row-major int64 so that torch::from_blob can wrap them as they are;
// a "shadow" entry (no neighbour) is the support set's size, as kpconv() expects.
struct PyramidLevel {
  float grid = 0.0f;     // m
  float radius = 0.0f;   // m, conv radius = conv_radius * grid
  int max_neighbors = 0; // H of this level
  std::vector<Eigen::Vector3f> points;
  // [size() x max_neighbors]: for each point its neighbours in this level within radius, nearest
  // first, padded with size().
  std::vector<int64_t> neighbors;
  // Only below the last level, both towards level l+1 ("next"):
  // [next.size() x max_neighbors]: for each point of the next level its neighbours in this level
  // within this level's radius (strided KPConv / max pooling), padded with size().
  std::vector<int64_t> pools;
  // [size()]: for each point of this level the index of its nearest point in the next level, or
  // of its parent (PyramidOptions::upsample), for nearest upsampling in the decoder.
  std::vector<int64_t> upsamples;

  std::size_t size() const { return points.size(); }
};

struct PointPyramid {
  std::vector<PyramidLevel> levels;
  // [input size]: for each input point the level-0 point (its voxel) it fell into.
  std::vector<int64_t> input_to_level0;
};

// The order of `points` along a Morton (Z-order) curve over cells of size `cell` (m): points near
// in space get near indices, so KPConv's neighbour gathers and the kd-tree queries hit the cache
// (subsampled levels are kept in this order). Ties keep the input order; deterministic.
std::vector<std::size_t> spatialOrder(const std::vector<Eigen::Vector3f>& points, float cell);

// Throws pls4d::Error (kConfig, field named) for non-positive grid/radius/caps/threads or no level.
void validatePyramidOptions(const PyramidOptions& options);

// Builds all levels: grid subsampling (each level from the previous one, grid doubled), radius
// neighbours with nanoflann, pooling and upsampling indices. Throws pls4d::Error for bad options,
// an empty input or non-finite coordinates.
PointPyramid buildPointPyramid(const std::vector<Eigen::Vector3f>& points, const PyramidOptions& options);

}  // namespace pls4d::model
