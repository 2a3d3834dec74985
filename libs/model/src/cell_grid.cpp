#include "cell_grid.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <mutex>
#include <utility>

#include "pls4d/core/parallel_ranges.hpp"
#include "pls4d/core/error.hpp"

namespace pls4d::model::detail {
namespace {

constexpr int kBits = 21;
constexpr int64_t kCells = int64_t{1} << kBits;
constexpr uint64_t kOutside = ~uint64_t{0};

uint32_t floatBits(float f) {
  uint32_t u;
  std::memcpy(&u, &f, sizeof u);
  return u;
}

uint64_t packKey(uint64_t cx, uint64_t cy, uint64_t cz) { return (cx << (2 * kBits)) | (cy << kBits) | cz; }

// Key of the lowest cell (dz = -1) of column k = 0..8, (dx, dy) = (k / 3 - 1, k % 3 - 1), of the
// 3 x 3 x 3 block around the cell `key`; the column's cells are that key + 0, 1, 2. Every field
// of a query's key is >= 1 and <= 2^21 - 2, so no field borrows or carries into the next.
uint64_t columnLow(uint64_t key, int k) {
  const auto dx = static_cast<uint64_t>(k / 3), dy = static_cast<uint64_t>(k % 3);
  return key + (dx << (2 * kBits)) + (dy << kBits) - packKey(1, 1, 1);
}

}  // namespace

uint64_t CellGrid::keyOf(const Eigen::Vector3f& p) const {
  uint64_t c[3];
  for (int a = 0; a < 3; ++a) {
    const double v = std::floor(static_cast<double>(p[a]) / cell_) - base_[a];
    // Support cells lie in [2, kCells - 3]; a query outside [1, kCells - 2] is a whole cell
    // (>= the radius) from all of them.
    if (!(v >= 1.0 && v <= static_cast<double>(kCells - 2))) return kOutside;
    c[a] = static_cast<uint64_t>(v);
  }
  return packKey(c[0], c[1], c[2]);
}

void CellGrid::sortByCell(const std::vector<Eigen::Vector3f>& points, std::vector<std::pair<uint64_t, uint32_t>>& keyed,
                          int threads) const {
  keyed.resize(points.size());
  // Sorted in slices, one per thread, then merged: the sort is most of a build's time.
  std::vector<std::pair<std::size_t, std::size_t>> slices;
  std::mutex m;
  parallelRanges(points.size(), threads, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) keyed[i] = {keyOf(points[i]), static_cast<uint32_t>(i)};
    std::sort(keyed.begin() + static_cast<std::ptrdiff_t>(begin), keyed.begin() + static_cast<std::ptrdiff_t>(end));
    std::lock_guard<std::mutex> lock(m);
    slices.emplace_back(begin, end);
  });
  std::sort(slices.begin(), slices.end());
  for (std::size_t k = 1; k < slices.size(); ++k) {
    std::inplace_merge(keyed.begin(), keyed.begin() + static_cast<std::ptrdiff_t>(slices[k].first),
                       keyed.begin() + static_cast<std::ptrdiff_t>(slices[k].second));
  }
}

std::optional<CellGrid> CellGrid::build(const std::vector<Eigen::Vector3f>& support, float cell, int threads) {
  CellGrid g;
  g.cell_ = cell;
  if (support.empty()) {
    g.cell_begin_.push_back(0);
    return g;
  }
  double lo[3], hi[3];
  for (int a = 0; a < 3; ++a) {
    lo[a] = std::numeric_limits<double>::max();
    hi[a] = std::numeric_limits<double>::lowest();
  }
  for (const auto& p : support) {
    for (int a = 0; a < 3; ++a) {
      const double c = std::floor(static_cast<double>(p[a]) / cell);
      lo[a] = std::min(lo[a], c);
      hi[a] = std::max(hi[a], c);
    }
  }
  for (int a = 0; a < 3; ++a) {
    if (!(hi[a] - lo[a] <= static_cast<double>(kCells - 5))) return std::nullopt;
    g.base_[a] = lo[a] - 2.0;
  }
  std::vector<std::pair<uint64_t, uint32_t>> keyed(support.size());
  g.sortByCell(support, keyed, threads);
  const std::size_t n = keyed.size();
  g.x_.resize(n);
  g.y_.resize(n);
  g.z_.resize(n);
  g.index_.resize(n);
  for (std::size_t s = 0; s < n; ++s) {
    const auto& p = support[keyed[s].second];
    g.x_[s] = p.x();
    g.y_[s] = p.y();
    g.z_[s] = p.z();
    g.index_[s] = keyed[s].second;
    if (s == 0 || keyed[s].first != keyed[s - 1].first) {
      g.cell_keys_.push_back(keyed[s].first);
      g.cell_begin_.push_back(static_cast<uint32_t>(s));
    }
  }
  g.cell_begin_.push_back(static_cast<uint32_t>(n));
  return g;
}

std::vector<int64_t> CellGrid::radiusNeighbors(const std::vector<Eigen::Vector3f>& queries, float radius, int cap,
                                               int threads) const {
  // Queries grouped by cell, cells in key order.
  std::vector<std::pair<uint64_t, uint32_t>> keyed(queries.size());
  sortByCell(queries, keyed, threads);
  return search(queries, keyed, radius, cap, threads);
}

std::vector<int64_t> CellGrid::selfNeighbors(const std::vector<Eigen::Vector3f>& support, float radius, int cap,
                                             int threads) const {
  if (support.size() != supportSize()) {
    throw Error(ErrorCode::kInvalidArgument, "CellGrid::selfNeighbors", "not the points the grid was built from");
  }
  // The support's own cell order: no sort.
  std::vector<std::pair<uint64_t, uint32_t>> keyed(support.size());
  for (std::size_t c = 0; c < cell_keys_.size(); ++c) {
    for (uint32_t s = cell_begin_[c]; s < cell_begin_[c + 1]; ++s) keyed[s] = {cell_keys_[c], index_[s]};
  }
  return search(support, keyed, radius, cap, threads);
}

std::vector<int64_t> CellGrid::search(const std::vector<Eigen::Vector3f>& queries,
                                      const std::vector<std::pair<uint64_t, uint32_t>>& keyed, float radius, int cap,
                                      int threads) const {
  const auto h = static_cast<std::size_t>(cap);
  const auto pad = static_cast<int64_t>(supportSize());
  std::vector<int64_t> out(queries.size() * h, pad);
  if (queries.empty() || supportSize() == 0) return out;

  std::vector<std::size_t> groups;  // start of each query cell in `keyed`, + end
  for (std::size_t i = 0; i < keyed.size(); ++i) {
    if (keyed[i].first == kOutside) break;  // sorted last; they keep the padding
    if (i == 0 || keyed[i].first != keyed[i - 1].first) groups.push_back(i);
  }
  if (groups.empty()) return out;
  std::size_t inside = keyed.size();
  while (inside > 0 && keyed[inside - 1].first == kOutside) --inside;
  groups.push_back(inside);

  const float r2 = radius * radius;
  const std::size_t num_groups = groups.size() - 1;
  parallelRanges(num_groups, threads, [&](std::size_t gbegin, std::size_t gend) {
    // One cursor per (dx, dy) column of the 3 x 3 x 3 block; keys of a column's lowest cell
    // grow with the query cell's key, so cursors only move forward.
    std::size_t cursor[9];
    {
      const uint64_t first = keyed[groups[gbegin]].first;
      for (int k = 0; k < 9; ++k) {
        const uint64_t lo = columnLow(first, k);
        cursor[k] = static_cast<std::size_t>(std::lower_bound(cell_keys_.begin(), cell_keys_.end(), lo) - cell_keys_.begin());
      }
    }
    const std::size_t cap_rows = h;  // a local: stores into `hit` could alias a captured one
    std::vector<float> cx, cy, cz, d2;
    std::vector<uint32_t> cid;
    std::vector<uint64_t> hit;
    for (std::size_t gi = gbegin; gi < gend; ++gi) {
      const uint64_t key = keyed[groups[gi]].first;
      // The 9 runs of candidates, copied into one block (shared by the cell's queries).
      std::size_t run_begin[9], run_end[9], m = 0;
      for (int k = 0; k < 9; ++k) {
        const uint64_t lo = columnLow(key, k);
        std::size_t& c = cursor[k];
        while (c < cell_keys_.size() && cell_keys_[c] < lo) ++c;
        std::size_t e = c;
        while (e < cell_keys_.size() && cell_keys_[e] <= lo + 2) ++e;
        run_begin[k] = cell_begin_[c];
        run_end[k] = cell_begin_[e];
        m += run_end[k] - run_begin[k];
      }
      cx.resize(m);
      cy.resize(m);
      cz.resize(m);
      cid.resize(m);
      for (std::size_t k = 0, o = 0; k < 9; ++k) {
        const auto b = static_cast<std::ptrdiff_t>(run_begin[k]), e = static_cast<std::ptrdiff_t>(run_end[k]);
        const auto at = static_cast<std::ptrdiff_t>(o);
        std::copy(x_.begin() + b, x_.begin() + e, cx.begin() + at);
        std::copy(y_.begin() + b, y_.begin() + e, cy.begin() + at);
        std::copy(z_.begin() + b, z_.begin() + e, cz.begin() + at);
        std::copy(index_.begin() + b, index_.begin() + e, cid.begin() + at);
        o += run_end[k] - run_begin[k];
      }
      d2.resize(m);
      hit.resize(m + 1);
      for (std::size_t qi = groups[gi]; qi < groups[gi + 1]; ++qi) {
        const uint32_t q = keyed[qi].second;
        const float px = queries[q].x(), py = queries[q].y(), pz = queries[q].z();
        for (std::size_t j = 0; j < m; ++j) {
          const float dx = cx[j] - px, dy = cy[j] - py, dz = cz[j] - pz;
          d2[j] = dx * dx + dy * dy + dz * dz;
        }
        // Hits as one integer each, distance bits above the index: a non-negative float's bits
        // order as the float, so (distance, index) compare as integers, ties by index.
        std::size_t hits = 0;
        for (std::size_t j = 0; j < m; ++j) {
          hit[hits] = (static_cast<uint64_t>(floatBits(d2[j])) << 32) | cid[j];
          hits += d2[j] < r2 ? 1 : 0;
        }
        std::size_t count = 0;
        if (cap_rows == 1) {
          // The nearest alone (upsampling): one pass of minima, not an insertion per hit.
          if (hits > 0) {
            uint64_t best = hit[0];
            for (std::size_t j = 1; j < hits; ++j) best = std::min(best, hit[j]);
            hit[0] = best;
            count = 1;
          }
        } else {
          // The nearest `cap`, by insertion into a sorted prefix (hits are a few dozen).
          for (std::size_t j = 0; j < hits; ++j) {
            const uint64_t v = hit[j];
            if (count == cap_rows && v >= hit[cap_rows - 1]) continue;
            std::size_t i = count < cap_rows ? count++ : cap_rows - 1;
            while (i > 0 && hit[i - 1] > v) {
              hit[i] = hit[i - 1];
              --i;
            }
            hit[i] = v;
          }
        }
        int64_t* row = out.data() + static_cast<std::size_t>(q) * cap_rows;
        for (std::size_t k = 0; k < count; ++k) row[k] = static_cast<int64_t>(hit[k] & 0xffffffffu);
      }
    }
  });
  return out;
}

}  // namespace pls4d::model::detail
