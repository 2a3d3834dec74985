#include "cell_grid.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <utility>

#include "pls4d/core/parallel_ranges.hpp"
#include "pls4d/core/error.hpp"

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define PLS4D_CELL_GRID_AVX512 1
#define PLS4D_TARGET_AVX512 __attribute__((target("avx512f")))
#endif

namespace pls4d::model::detail {
namespace {

constexpr int kBits = 21;
constexpr int64_t kCells = int64_t{1} << kBits;
constexpr uint64_t kOutside = ~uint64_t{0};
// Hits up to which the vector path ranks by counting (quadratic), beyond which it sorts.
constexpr std::size_t kMaxRanked = 256;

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

// A query cell's candidates as columns, padded to a multiple of 16 with points too far away to
// be hits, so the vector path needs no tail.
struct Candidates {
  std::vector<float> x, y, z;
  std::vector<uint32_t> id;
  // Room for m candidates and the padding after them (the first m are the caller's to write).
  void resize(std::size_t m) {
    const std::size_t padded = (m + 15) / 16 * 16;
    x.resize(padded);
    y.resize(padded);
    z.resize(padded);
    id.resize(padded);
    std::fill(x.begin() + static_cast<std::ptrdiff_t>(m), x.end(), kFar);
    std::fill(y.begin() + static_cast<std::ptrdiff_t>(m), y.end(), kFar);
    std::fill(z.begin() + static_cast<std::ptrdiff_t>(m), z.end(), kFar);
  }
  static constexpr float kFar = 1e30f;  // its squared distance is inf, never below r2
};

// Room past the candidates in the hit buffer: the vector path stores whole registers.
constexpr std::size_t kHitSlack = 48;

// Writes the `cap` nearest of the m candidates within r2 of p into row (nearest first, equal
// distances by index; the rest of the row keeps its padding). `hit`: room for m keys.
// `d2`: room for m distances (a loop of its own, which the compiler vectorises).
void nearestPortable(const Candidates& c, std::size_t m, const Eigen::Vector3f& p, float r2, std::size_t cap,
                     float* d2, uint64_t* hit, int64_t* row) {
  const float px = p.x(), py = p.y(), pz = p.z();
  for (std::size_t j = 0; j < m; ++j) {
    const float dx = c.x[j] - px, dy = c.y[j] - py, dz = c.z[j] - pz;
    d2[j] = dx * dx + dy * dy + dz * dz;
  }
  // Hits as one integer each, distance bits above the index: a non-negative float's bits order
  // as the float, so (distance, index) compare as integers, ties by index.
  std::size_t hits = 0;
  for (std::size_t j = 0; j < m; ++j) {
    hit[hits] = (static_cast<uint64_t>(floatBits(d2[j])) << 32) | c.id[j];
    hits += d2[j] < r2 ? 1 : 0;
  }
  std::size_t count = 0;
  if (cap == 1) {
    // The nearest alone (upsampling): one pass of minima, not an insertion per hit.
    if (hits > 0) {
      hit[0] = *std::min_element(hit, hit + hits);
      count = 1;
    }
  } else {
    // The nearest `cap`, by insertion into a sorted prefix (hits are a few dozen).
    for (std::size_t j = 0; j < hits; ++j) {
      const uint64_t v = hit[j];
      if (count == cap && v >= hit[cap - 1]) continue;
      std::size_t i = count < cap ? count++ : cap - 1;
      while (i > 0 && hit[i - 1] > v) {
        hit[i] = hit[i - 1];
        --i;
      }
      hit[i] = v;
    }
  }
  for (std::size_t k = 0; k < count; ++k) row[k] = static_cast<int64_t>(hit[k] & 0xffffffffu);
}

#ifdef PLS4D_CELL_GRID_AVX512
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"  // GCC 12's own _mm512_undefined_*()
// Copies support slots [b, e) (columns x, y, z, index) to candidates from slot o on, 16 per
// masked load and store: a column's run is a few to a few dozen points, which element by element
// had been as much of the search's time as the distances.
PLS4D_TARGET_AVX512 void copyRunAvx512(const float* x, const float* y, const float* z, const uint32_t* id,
                                       std::size_t b, std::size_t e, Candidates& c, std::size_t o) {
  for (std::size_t j = b; j < e; j += 16, o += 16) {
    const std::size_t left = e - j;
    const auto mask = static_cast<__mmask16>(left >= 16 ? 0xffffu : (1u << left) - 1u);
    _mm512_mask_storeu_ps(c.x.data() + o, mask, _mm512_maskz_loadu_ps(mask, x + j));
    _mm512_mask_storeu_ps(c.y.data() + o, mask, _mm512_maskz_loadu_ps(mask, y + j));
    _mm512_mask_storeu_ps(c.z.data() + o, mask, _mm512_maskz_loadu_ps(mask, z + j));
    _mm512_mask_storeu_epi32(c.id.data() + o, mask, _mm512_maskz_loadu_epi32(mask, id + j));
  }
}

// The same with AVX-512 (the search was the pyramid's largest cost, most of it the branches of
// the insertion): 16 distances per instruction, the hits compressed into keys without a branch,
// and each hit's place in the row found by counting the keys below it (hits are distinct), for 8
// hits per compare. The products are rounded one by one as the portable path rounds them (no FMA), so
// both give the same rows.
PLS4D_TARGET_AVX512 void nearestAvx512(const Candidates& c, std::size_t m, const Eigen::Vector3f& p, float r2,
                                       std::size_t cap, uint64_t* hit, int64_t* row) {
  constexpr int kRound = _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC;
  const __m512 px = _mm512_set1_ps(p.x()), py = _mm512_set1_ps(p.y()), pz = _mm512_set1_ps(p.z());
  const __m512 r2v = _mm512_set1_ps(r2);
  const std::size_t padded = (m + 15) / 16 * 16;
  const __m512i none = _mm512_set1_epi64(-1);
  __m512i best = none;
  std::size_t hits = 0;
  for (std::size_t j = 0; j < padded; j += 16) {
    const __m512 dx = _mm512_sub_ps(_mm512_loadu_ps(c.x.data() + j), px);
    const __m512 dy = _mm512_sub_ps(_mm512_loadu_ps(c.y.data() + j), py);
    const __m512 dz = _mm512_sub_ps(_mm512_loadu_ps(c.z.data() + j), pz);
    const __m512 d2 = _mm512_add_round_ps(
        _mm512_add_round_ps(_mm512_mul_round_ps(dx, dx, kRound), _mm512_mul_round_ps(dy, dy, kRound), kRound),
        _mm512_mul_round_ps(dz, dz, kRound), kRound);
    const __mmask16 in = _mm512_cmp_ps_mask(d2, r2v, _CMP_LT_OQ);
    if (!in) continue;
    const __m512i bits = _mm512_castps_si512(d2);
    const __m512i ids = _mm512_loadu_si512(c.id.data() + j);
    const __m512i lo = _mm512_or_si512(_mm512_slli_epi64(_mm512_cvtepu32_epi64(_mm512_castsi512_si256(bits)), 32),
                                       _mm512_cvtepu32_epi64(_mm512_castsi512_si256(ids)));
    const __m512i hi =
        _mm512_or_si512(_mm512_slli_epi64(_mm512_cvtepu32_epi64(_mm512_extracti64x4_epi64(bits, 1)), 32),
                        _mm512_cvtepu32_epi64(_mm512_extracti64x4_epi64(ids, 1)));
    const auto in_lo = static_cast<__mmask8>(in & 0xff), in_hi = static_cast<__mmask8>(in >> 8);
    if (cap == 1) {
      best = _mm512_mask_min_epu64(best, in_lo, best, lo);
      best = _mm512_mask_min_epu64(best, in_hi, best, hi);
      continue;
    }
    // Compressed in a register, then stored whole (a compressing store is slow on some CPUs).
    _mm512_storeu_si512(hit + hits, _mm512_maskz_compress_epi64(in_lo, lo));
    hits += static_cast<std::size_t>(__builtin_popcount(in_lo));
    _mm512_storeu_si512(hit + hits, _mm512_maskz_compress_epi64(in_hi, hi));
    hits += static_cast<std::size_t>(__builtin_popcount(in_hi));
  }
  if (cap == 1) {
    const uint64_t nearest = _mm512_reduce_min_epu64(best);
    if (nearest != ~uint64_t{0}) row[0] = static_cast<int64_t>(nearest & 0xffffffffu);
    return;
  }
  if (hits > kMaxRanked) {  // counting is quadratic: a sort beyond a few hundred hits
    const std::size_t count = std::min(hits, cap);
    std::partial_sort(hit, hit + count, hit + hits);
    for (std::size_t k = 0; k < count; ++k) row[k] = static_cast<int64_t>(hit[k] & 0xffffffffu);
    return;
  }
  // Lanes past the hits count as above all (the slack holds four registers' worth).
  for (std::size_t k = 0; k < 4; ++k) _mm512_storeu_si512(hit + hits + 8 * k, none);
  // Ranks of 8 hits per register: each hit j adds 1 in the lanes it is below. Up to 32 hits
  // (nearly every query) in four registers at once, whose four chains of adds run side by side.
  const __m512i one = _mm512_set1_epi64(1);
  for (std::size_t b = 0; b < hits; b += 32) {
    const __m512i b0 = _mm512_loadu_si512(hit + b), b1 = _mm512_loadu_si512(hit + b + 8);
    const __m512i b2 = _mm512_loadu_si512(hit + b + 16), b3 = _mm512_loadu_si512(hit + b + 24);
    __m512i r0 = _mm512_setzero_si512(), r1 = r0, r2 = r0, r3 = r0;
    for (std::size_t j = 0; j < hits; ++j) {
      const __m512i v = _mm512_set1_epi64(static_cast<long long>(hit[j]));
      r0 = _mm512_mask_add_epi64(r0, _mm512_cmplt_epu64_mask(v, b0), r0, one);
      r1 = _mm512_mask_add_epi64(r1, _mm512_cmplt_epu64_mask(v, b1), r1, one);
      r2 = _mm512_mask_add_epi64(r2, _mm512_cmplt_epu64_mask(v, b2), r2, one);
      r3 = _mm512_mask_add_epi64(r3, _mm512_cmplt_epu64_mask(v, b3), r3, one);
    }
    // Each hit ranked below `cap` goes to its place in the row (a scatter: the ranks are distinct).
    const __m512i low = _mm512_set1_epi64(0xffffffff), capv = _mm512_set1_epi64(static_cast<long long>(cap));
    const __m512i blocks[4] = {b0, b1, b2, b3}, ranks[4] = {r0, r1, r2, r3};
    for (std::size_t k = 0; k < 4 && b + 8 * k < hits; ++k) {
      const std::size_t valid = std::min<std::size_t>(hits - b - 8 * k, 8);
      const auto lanes = static_cast<__mmask8>(_mm512_cmplt_epu64_mask(ranks[k], capv) & ((1u << valid) - 1u));
      _mm512_mask_i64scatter_epi64(row, lanes, ranks[k], _mm512_and_si512(blocks[k], low), 8);
    }
  }
}
#pragma GCC diagnostic pop
#endif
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
  parallelRanges(points.size(), threads, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) keyed[i] = {keyOf(points[i]), static_cast<uint32_t>(i)};
  });
  sortKeyed(keyed);
}

void sortKeyed(std::vector<std::pair<uint64_t, uint32_t>>& keyed) {
  // Each field's span over these keys: the keys ranked as numbers (x, y, z) in a box of
  // nx * ny * nz, whose few bits a two-pass LSD radix sort orders. Stable, and `keyed` comes in
  // index order, so ties stay by index: the order std::sort gives the pairs. std::sort (in two
  // slices and a merge) had been a quarter of the cell-grid work; Boost's spreadsort of the same
  // pairs gained nothing visible.
  const std::size_t n = keyed.size();
  constexpr uint64_t kField = (uint64_t{1} << kBits) - 1;
  uint64_t lo[3] = {kField, kField, kField}, hi[3] = {0, 0, 0};
  std::size_t inside = 0;
  for (const auto& [key, index] : keyed) {
    if (key == kOutside) continue;
    ++inside;
    for (int a = 0; a < 3; ++a) {
      const uint64_t c = (key >> (kBits * (2 - a))) & kField;
      lo[a] = std::min(lo[a], c);
      hi[a] = std::max(hi[a], c);
    }
  }
  if (inside == 0) return;  // every key kOutside: already in index order
  const uint64_t ny = hi[1] - lo[1] + 1, nz = hi[2] - lo[2] + 1;
  const uint64_t cells = (hi[0] - lo[0] + 1) * ny * nz;  // < 2^63: each span < 2^21
  constexpr int kDigit = 11;
  constexpr std::size_t kBuckets = std::size_t{1} << kDigit;
  int bits = 1;
  while (bits < 64 && (uint64_t{1} << bits) <= cells) ++bits;  // rank `cells` (kOutside) fits too
  if (bits > 3 * kDigit) {  // a sparse box: comparison sort
    std::sort(keyed.begin(), keyed.end());
    return;
  }
  auto rank = [&](uint64_t key) {
    if (key == kOutside) return cells;
    const uint64_t x = ((key >> (2 * kBits)) & kField) - lo[0], y = ((key >> kBits) & kField) - lo[1],
                   z = (key & kField) - lo[2];
    return (x * ny + y) * nz + z;
  };
  std::vector<uint64_t> ranks(n), ranks_tmp(n);
  for (std::size_t i = 0; i < n; ++i) ranks[i] = rank(keyed[i].first);
  std::vector<std::pair<uint64_t, uint32_t>> tmp(n);
  std::vector<std::size_t> count(kBuckets);
  for (int shift = 0; shift < bits; shift += kDigit) {
    std::fill(count.begin(), count.end(), 0);
    for (std::size_t i = 0; i < n; ++i) ++count[(ranks[i] >> shift) & (kBuckets - 1)];
    std::size_t sum = 0;
    for (auto& c : count) sum += std::exchange(c, sum);
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t to = count[(ranks[i] >> shift) & (kBuckets - 1)]++;
      tmp[to] = keyed[i];
      ranks_tmp[to] = ranks[i];
    }
    keyed.swap(tmp);
    ranks.swap(ranks_tmp);
  }
}

std::optional<CellGrid> CellGrid::build(const std::vector<Eigen::Vector3f>& support, float cell, int threads,
                                        Kernel kernel) {
  CellGrid g;
  g.cell_ = cell;
#ifdef PLS4D_CELL_GRID_AVX512
  static const bool has_avx512 = __builtin_cpu_supports("avx512f");
  g.vector_ = kernel == Kernel::kFastest && has_avx512;
#else
  (void)kernel;
#endif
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
    Candidates cand;
    std::vector<float> d2;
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
      cand.resize(m);
#ifdef PLS4D_CELL_GRID_AVX512
      if (vector_) {
        for (std::size_t k = 0, o = 0; k < 9; o += run_end[k] - run_begin[k], ++k) {
          copyRunAvx512(x_.data(), y_.data(), z_.data(), index_.data(), run_begin[k], run_end[k], cand, o);
        }
      } else
#endif
      {
        // Element by element: the runs are a few points each, too short for a call to memmove.
        for (std::size_t k = 0, o = 0; k < 9; ++k) {
          for (std::size_t j = run_begin[k]; j < run_end[k]; ++j, ++o) {
            cand.x[o] = x_[j];
            cand.y[o] = y_[j];
            cand.z[o] = z_[j];
            cand.id[o] = index_[j];
          }
        }
      }
      d2.resize(m);
      hit.resize(cand.x.size() + kHitSlack);
      for (std::size_t qi = groups[gi]; qi < groups[gi + 1]; ++qi) {
        const uint32_t q = keyed[qi].second;
        int64_t* row = out.data() + static_cast<std::size_t>(q) * cap_rows;
#ifdef PLS4D_CELL_GRID_AVX512
        if (vector_) {
          nearestAvx512(cand, m, queries[q], r2, cap_rows, hit.data(), row);
          continue;
        }
#endif
        nearestPortable(cand, m, queries[q], r2, cap_rows, d2.data(), hit.data(), row);
      }
    }
  });
  return out;
}

}  // namespace pls4d::model::detail
