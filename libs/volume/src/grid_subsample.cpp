#include "pls4d/volume/grid_subsample.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>

#include "pls4d/core/error.hpp"
#include "pls4d/core/parallel_ranges.hpp"

namespace pls4d::volume {
namespace {

constexpr int kBitsPerAxis = 21;
constexpr std::int64_t kMaxCells = std::int64_t{1} << kBitsPerAxis;
const char* const kWhere = "gridSubsample";

// Most frequent label of a voxel's members; ties go to the smallest label so the result does
// not depend on point order.
std::uint32_t majority(std::vector<std::uint32_t>& scratch) {
  std::sort(scratch.begin(), scratch.end());
  std::uint32_t best = scratch.front();
  std::size_t best_count = 0;
  for (std::size_t i = 0; i < scratch.size();) {
    std::size_t j = i;
    while (j < scratch.size() && scratch[j] == scratch[i]) ++j;
    if (j - i > best_count) {
      best_count = j - i;
      best = scratch[i];
    }
    i = j;
  }
  return best;
}

// Open-addressing table from voxel key to voxel id (linear probing, power-of-two size, load
// <= 0.5). Written by hand because std::unordered_map allocates a node per voxel: on a real
// 125k-point scan this table makes gridSubsample 2x faster (9 vs 18-22 ms CPU, README).
class VoxelTable {
 public:
  explicit VoxelTable(std::size_t n) {
    std::size_t size = 16;
    while (size < 2 * n) size <<= 1;
    mask_ = size - 1;
    keys_.assign(size, kEmpty);
    ids_.resize(size);
  }
  // Voxel id of `key`, `next_id` (and inserted) when new.
  std::uint32_t findOrInsert(std::uint64_t key, std::uint32_t next_id, bool& inserted) {
    std::size_t slot = static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ull) >> 20) & mask_;
    while (true) {
      if (keys_[slot] == key) {
        inserted = false;
        return ids_[slot];
      }
      if (keys_[slot] == kEmpty) {
        keys_[slot] = key;
        ids_[slot] = next_id;
        inserted = true;
        return next_id;
      }
      slot = (slot + 1) & mask_;
    }
  }

 private:
  // Keys use 63 bits (3 x 21), so all ones is never a key.
  static constexpr std::uint64_t kEmpty = ~std::uint64_t{0};
  std::size_t mask_ = 0;
  std::vector<std::uint64_t> keys_;
  std::vector<std::uint32_t> ids_;
};

}  // namespace

GridResult gridSubsample(const GridInput& in, float voxel_size, int threads) {
  if (!(voxel_size > 0.0f) || !std::isfinite(voxel_size)) {
    throw Error(ErrorCode::kInvalidArgument, kWhere, "voxel size must be positive and finite");
  }
  if (in.count > 0 && in.xyz == nullptr) throw Error(ErrorCode::kInvalidArgument, kWhere, "null xyz array");
  if (in.xyz_stride < 3) throw Error(ErrorCode::kInvalidArgument, kWhere, "xyz stride must be >= 3");
  if (in.num_features > 0 && in.count > 0 && in.features == nullptr) {
    throw Error(ErrorCode::kInvalidArgument, kWhere, "num_features > 0 but null feature array");
  }
  if (in.count >= std::numeric_limits<std::uint32_t>::max()) {
    throw Error(ErrorCode::kInvalidArgument, kWhere, "too many points for 32-bit indices");
  }
  if (threads < 1) throw Error(ErrorCode::kInvalidArgument, kWhere, "threads must be >= 1");

  GridResult out;
  out.num_features = in.num_features;
  const std::size_t n = in.count;
  out.point_to_voxel.resize(n);
  if (n == 0) {
    out.offsets.assign(1, 0);
    return out;
  }

  // Every pass but the numbering of the voxels (in order of first point) runs on `threads`
  // slices; each slice's findings are merged under the lock, so the result is the serial one.
  std::mutex merge;
  double lo[3] = {std::numeric_limits<double>::max(), std::numeric_limits<double>::max(),
                  std::numeric_limits<double>::max()};
  std::size_t first_non_finite = n;
  parallelRanges(n, threads, [&](std::size_t begin, std::size_t end) {
    double slice_lo[3] = {lo[0], lo[1], lo[2]};
    std::size_t bad = n;
    for (std::size_t i = begin; i < end && bad == n; ++i) {
      const float* p = in.xyz + i * in.xyz_stride;
      for (int a = 0; a < 3; ++a) {
        if (!std::isfinite(p[a])) bad = i;
        slice_lo[a] = std::min(slice_lo[a], static_cast<double>(p[a]));
      }
    }
    std::lock_guard<std::mutex> lock(merge);
    first_non_finite = std::min(first_non_finite, bad);
    for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], slice_lo[a]);
  });
  if (first_non_finite < n) {
    throw Error(ErrorCode::kInvalidArgument, kWhere,
                "point " + std::to_string(first_non_finite) + " has a non-finite coordinate");
  }
  // Cells are counted from the box minimum snapped to the grid, so voxel borders stay at
  // multiples of voxel_size whatever the data (a translated cloud gives the same voxels).
  const double v = voxel_size;
  std::int64_t base[3];
  for (int a = 0; a < 3; ++a) base[a] = static_cast<std::int64_t>(std::floor(lo[a] / v));

  std::vector<std::uint64_t> keys(n);
  bool too_wide = false;
  parallelRanges(n, threads, [&](std::size_t begin, std::size_t end) {
    bool wide = false;
    for (std::size_t i = begin; i < end; ++i) {
      const float* p = in.xyz + i * in.xyz_stride;
      std::uint64_t key = 0;
      for (int a = 0; a < 3; ++a) {
        const std::int64_t c = static_cast<std::int64_t>(std::floor(p[a] / v)) - base[a];
        wide = wide || c < 0 || c >= kMaxCells;
        key |= static_cast<std::uint64_t>(c & (kMaxCells - 1)) << (kBitsPerAxis * a);
      }
      keys[i] = key;
    }
    if (wide) {
      std::lock_guard<std::mutex> lock(merge);
      too_wide = true;
    }
  });
  if (too_wide) {
    throw Error(ErrorCode::kInvalidArgument, kWhere,
                "point cloud spans more than 2^21 voxels along an axis (voxel " + std::to_string(voxel_size) + " m)");
  }

  VoxelTable cells(n);
  std::vector<std::uint32_t> counts;
  counts.reserve(n / 2);
  for (std::size_t i = 0; i < n; ++i) {
    bool inserted = false;
    const std::uint32_t id = cells.findOrInsert(keys[i], static_cast<std::uint32_t>(counts.size()), inserted);
    if (inserted) counts.push_back(0);
    ++counts[id];
    out.point_to_voxel[i] = id;
  }

  const std::size_t m = counts.size();
  out.offsets.resize(m + 1);
  out.offsets[0] = 0;
  for (std::size_t k = 0; k < m; ++k) out.offsets[k + 1] = out.offsets[k] + counts[k];
  out.members.resize(n);
  {
    std::vector<std::uint32_t> fill(out.offsets.begin(), out.offsets.end() - 1);
    for (std::size_t i = 0; i < n; ++i) out.members[fill[out.point_to_voxel[i]]++] = static_cast<std::uint32_t>(i);
  }

  // Sums in double: coordinates far from zero would lose the barycentre's precision in float.
  const std::size_t f = in.num_features;
  out.points.resize(m * 3);
  out.features.resize(m * f);
  if (in.labels != nullptr) out.labels.resize(m);
  parallelRanges(m, threads, [&](std::size_t kbegin, std::size_t kend) {
    std::vector<double> acc(3 + f);
    std::vector<std::uint32_t> scratch;
    for (std::size_t k = kbegin; k < kend; ++k) {
      std::fill(acc.begin(), acc.end(), 0.0);
      const std::uint32_t b = out.offsets[k];
      const std::uint32_t e = out.offsets[k + 1];
      for (std::uint32_t j = b; j < e; ++j) {
        const std::size_t i = out.members[j];
        const float* p = in.xyz + i * in.xyz_stride;
        acc[0] += p[0];
        acc[1] += p[1];
        acc[2] += p[2];
        const float* q = in.features + i * f;
        for (std::size_t c = 0; c < f; ++c) acc[3 + c] += q[c];
      }
      const double inv = 1.0 / static_cast<double>(e - b);
      for (int a = 0; a < 3; ++a)
        out.points[k * 3 + static_cast<std::size_t>(a)] = static_cast<float>(acc[static_cast<std::size_t>(a)] * inv);
      for (std::size_t c = 0; c < f; ++c) out.features[k * f + c] = static_cast<float>(acc[3 + c] * inv);
      if (in.labels != nullptr) {
        scratch.clear();
        for (std::uint32_t j = b; j < e; ++j) scratch.push_back(in.labels[out.members[j]]);
        out.labels[k] = majority(scratch);
      }
    }
  });
  return out;
}

}  // namespace pls4d::volume
