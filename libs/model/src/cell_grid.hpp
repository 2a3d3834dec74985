#pragma once
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

namespace pls4d::model::detail {

// Capped radius neighbours by a uniform grid of cells as large as the search radius: the support
// points are sorted by cell, so a query's candidates are the 27 cells around its own, 9 runs of
// 3 cells that lie next to each other in that order. Queries are taken cell by cell (in sorted
// order), so each cell's candidates are gathered once for all its queries and the 9 runs are
// found by cursors that only move forward: no tree descent, no hashing. Written here because
// nanoflann's kd-tree (the fallback) answers each query alone, which on a pyramid level (voxel
// barycentres, radius 2.5 voxels) costs several times more (bench_pyramid).
class CellGrid {
 public:
  // The search's inner loop: AVX-512 where the CPU has it, or the portable one (for tests: both
  // give the same rows).
  enum class Kernel { kFastest, kPortable };

  // nullopt when the support spans more cells than the 21-bit cell keys hold (some 2 million
  // cells an axis: hundreds of km at a pyramid's radii); the caller then uses a kd-tree.
  static std::optional<CellGrid> build(const std::vector<Eigen::Vector3f>& support, float cell, int threads = 1,
                                       Kernel kernel = Kernel::kFastest);

  // Row-major [queries x cap]: for each query the indices of its support points within `radius`
  // (radius <= the cell edge), nearest first, equal distances by index, padded with the
  // support's size. Deterministic whatever `threads`.
  std::vector<int64_t> radiusNeighbors(const std::vector<Eigen::Vector3f>& queries, float radius, int cap,
                                       int threads) const;

  // The same for the support points themselves as queries (`support`: the points given to
  // build()), in the grid's own cell order, without sorting them again.
  std::vector<int64_t> selfNeighbors(const std::vector<Eigen::Vector3f>& support, float radius, int cap,
                                     int threads) const;

  std::size_t supportSize() const { return index_.size(); }
  // Whether the search runs the AVX-512 loop.
  bool vectorised() const { return vector_; }

 private:
  CellGrid() = default;
  // Key of a point's cell, or kOutside for a query beyond the support's cells and their ring.
  uint64_t keyOf(const Eigen::Vector3f& p) const;
  // (cell key, index) of every point, sorted (queries outside the grid last).
  void sortByCell(const std::vector<Eigen::Vector3f>& points, std::vector<std::pair<uint64_t, uint32_t>>& keyed,
                  int threads) const;
  // `keyed`: (cell key, query index), sorted; queries outside the grid come last.
  std::vector<int64_t> search(const std::vector<Eigen::Vector3f>& queries,
                              const std::vector<std::pair<uint64_t, uint32_t>>& keyed, float radius, int cap,
                              int threads) const;

  float cell_ = 0.0f;
  bool vector_ = false;  // the AVX-512 search
  double base_[3] = {0.0, 0.0, 0.0};  // lowest cell index of the support, per axis, minus 2
  // Support points in cell order, as columns (the distance loop vectorises over them).
  std::vector<float> x_, y_, z_;
  std::vector<uint32_t> index_;       // original index of each sorted point
  std::vector<uint64_t> cell_keys_;   // occupied cells, increasing
  std::vector<uint32_t> cell_begin_;  // first sorted point of each occupied cell, + end sentinel
};

// Sorts (cell key, index) pairs that come in index order, keys packed as the grid packs them or
// all ones (outside), into the order std::sort gives them; a radix sort where the keys span a
// small box.
void sortKeyed(std::vector<std::pair<uint64_t, uint32_t>>& keyed);

}  // namespace pls4d::model::detail
