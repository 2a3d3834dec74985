#include "pls4d/model/kpconv_op.hpp"

#include <ATen/Parallel.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

#include "pls4d/core/error.hpp"
#include "block_gemm.hpp"
#include "pls4d/model/blas_kernels.hpp"

namespace pls4d::model {
namespace {

using torch::Tensor;
using torch::autograd::AutogradContext;
using torch::autograd::variable_list;

// Queries per parallel task: enough work per task (about 0.1 ms) to hide the scheduling.
constexpr int64_t kGrain = 64;
// Input channels up to which inference of 16-64 outputs multiplies in registers instead of
// gathering a row.
constexpr int64_t kDirectMaxCin = 8;
// Outputs up to which the bottleneck widths' inference keeps its row in registers.
constexpr int64_t kBottleneckMaxCout = 8;

void check(bool ok, const std::string& field, const std::string& msg) {
  if (!ok) throw Error(ErrorCode::kInvalidArgument, "kpconv: " + field, msg);
}

std::string shapeOf(const Tensor& t) {
  std::string s = "[";
  for (int64_t i = 0; i < t.dim(); ++i) s += (i ? "," : "") + std::to_string(t.size(i));
  return s + "]";
}

void validate(const Tensor& query, const Tensor& support, const Tensor& neighbors, const Tensor& features,
              const Tensor& kernel_points, const Tensor& weights, double extent) {
  for (const auto& [t, name] :
       {std::pair{&query, "query"}, std::pair{&support, "support"}, std::pair{&kernel_points, "kernel_points"}}) {
    check(t->defined() && t->dim() == 2 && t->size(1) == 3, name, "must be [*,3], got " + shapeOf(*t));
  }
  check(neighbors.defined() && neighbors.dim() == 2 && neighbors.size(0) == query.size(0), "neighbors",
        "must be [M,H] with M = query rows, got " + shapeOf(neighbors));
  check(neighbors.scalar_type() == torch::kLong, "neighbors", "must be int64");
  check(features.defined() && features.dim() == 2 && features.size(0) == support.size(0), "features",
        "must be [N,Cin] with N = support rows, got " + shapeOf(features));
  check(weights.defined() && weights.dim() == 3 && weights.size(0) == kernel_points.size(0) &&
            weights.size(1) == features.size(1),
        "weights", "must be [K,Cin,Cout], got " + shapeOf(weights));
  check(kernel_points.size(0) >= 1, "kernel_points", "needs at least one point");
  for (const auto& [t, name] : {std::pair{&query, "query"}, std::pair{&support, "support"},
                                std::pair{&kernel_points, "kernel_points"}, std::pair{&weights, "weights"}}) {
    check(t->scalar_type() == features.scalar_type(), name, "must have the dtype of features");
  }
  check(extent > 0.0 && std::isfinite(extent), "extent", "must be positive, got " + std::to_string(extent));
  if (neighbors.numel() > 0) {
    const int64_t lo = neighbors.min().item<int64_t>();
    const int64_t hi = neighbors.max().item<int64_t>();
    check(lo >= 0 && hi <= support.size(0), "neighbors",
          "indices must be in [0, N] (N = shadow), got [" + std::to_string(lo) + ", " + std::to_string(hi) +
              "] with N = " + std::to_string(support.size(0)));
  }
}

// The raw inputs of one call, contiguous.
template <typename T>
struct Inputs {
  const T* query;
  const T* support;
  const int64_t* neighbors;
  const T* features;
  const T* kernel;
  int64_t n, h, k, cin;
  T extent;
};

// Calls fn(support, kernel, weight) for every non-zero influence max(0, 1 - |y - q - x_k| / extent)
// of query m's neighbours y. A neighbour lies within `extent` of 1-2 of the K kernel points
// (extent 1.2 grid, kernel radius 1.65 grid), so the callers' Cin-wide work is done only there
// and nothing of size M x H x K x Cin is formed.
template <typename T, typename Fn>
void visitInfluences(const Inputs<T>& in, int64_t m, Fn&& fn) {
  const T inv_extent = T(1) / in.extent;
  const T extent_sq = in.extent * in.extent;
  const T* q = in.query + m * 3;
  const int64_t* nb = in.neighbors + m * in.h;
  for (int64_t j = 0; j < in.h; ++j) {
    const int64_t s = nb[j];
    if (s >= in.n) continue;  // shadow neighbour: influence 0
    const T dx = in.support[s * 3] - q[0], dy = in.support[s * 3 + 1] - q[1], dz = in.support[s * 3 + 2] - q[2];
    for (int64_t kp = 0; kp < in.k; ++kp) {
      const T ex = dx - in.kernel[kp * 3], ey = dy - in.kernel[kp * 3 + 1], ez = dz - in.kernel[kp * 3 + 2];
      const T d2 = ex * ex + ey * ey + ez * ez;
      if (d2 < extent_sq) fn(s, kp, T(1) - std::sqrt(d2) * inv_extent);
    }
  }
}

// row [K*Cin] = sum_h influence(h,k) * features[nb(h)] for query m (paper Eq. 1 before the
// weight product). Portable version: any dtype and K.
template <typename T>
void gatherRowPortable(const Inputs<T>& in, int64_t m, T* row) {
  const int64_t cin = in.cin;
  const T* features = in.features;  // a local: the stores below cannot alias it
  std::fill(row, row + in.k * cin, T(0));  // row by row: zeroed in L1
  visitInfluences(in, m, [&](int64_t s, int64_t kp, T w) {
    const T* __restrict f = features + s * cin;
    T* __restrict out = row + kp * cin;
    for (int64_t c = 0; c < cin; ++c) out[c] += w * f[c];
  });
}

// acc[nb(h)] += influence(h,k) * grad_row[k] for query m: the transpose of the gather.
template <typename T>
void scatterRowPortable(const Inputs<T>& in, int64_t m, const T* grad_row, T* acc) {
  const int64_t cin = in.cin;
  visitInfluences(in, m, [&](int64_t s, int64_t kp, T w) {
    const T* __restrict src = grad_row + kp * cin;
    T* __restrict dst = acc + s * cin;
    for (int64_t c = 0; c < cin; ++c) dst[c] += w * src[c];
  });
}

#if defined(__x86_64__) && defined(__GNUC__)
#define PLS4D_KPCONV_AVX512 1
#define PLS4D_TARGET_AVX512 __attribute__((target("avx512f,avx512vl,avx512bw,avx512dq,fma")))

// The same for float and K <= 16 with AVX-512: the K kernel points sit in the 16 lanes, so the
// distance test of one neighbour is 7 vector instructions instead of K scalar branches (2.3x on
// the whole gather; the test dominated it). Lanes >= K hold far-away points: influence 0.
struct KernelLanes {
  alignas(64) float x[16], y[16], z[16];
  explicit KernelLanes(const Inputs<float>& in) {
    for (int64_t kp = 0; kp < 16; ++kp) {
      const bool real = kp < in.k;
      x[kp] = real ? in.kernel[kp * 3] : 1e30f;
      y[kp] = real ? in.kernel[kp * 3 + 1] : 1e30f;
      z[kp] = real ? in.kernel[kp * 3 + 2] : 1e30f;
    }
  }
};

// GCC 12's avx512fintrin.h trips -Wmaybe-uninitialized on its own _mm512_undefined_ps().
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
// y[0, n) += w x[0, n), 16 channels per instruction and a masked tail. Written out: the
// vectoriser's version of this loop put run-time alias checks, reloads of the captured sizes and
// a scalar remainder around what is 4 FMAs at 64 channels.
PLS4D_TARGET_AVX512 inline void axpyAvx512(__m512 w, const float* x, float* y, int64_t n) {
  int64_t c = 0;
  for (; c + 16 <= n; c += 16) {
    _mm512_storeu_ps(y + c, _mm512_fmadd_ps(w, _mm512_loadu_ps(x + c), _mm512_loadu_ps(y + c)));
  }
  if (c < n) {
    const auto tail = static_cast<__mmask16>((1u << (n - c)) - 1u);
    _mm512_mask_storeu_ps(y + c, tail,
                          _mm512_fmadd_ps(w, _mm512_maskz_loadu_ps(tail, x + c), _mm512_maskz_loadu_ps(tail, y + c)));
  }
}

// Calls visit(s, mask, weight) for each neighbour s of query m within reach of a kernel point:
// `mask` the kernel points it reaches, `weight` their influences (lanes outside the mask are not
// influences). The K kernel points sit in the lanes, so a neighbour's distance test is 7 vector
// instructions. `Visit` is a functor whose operator() is PLS4D_TARGET_AVX512 (a lambda's body
// would be compiled for the baseline CPU and could not take the intrinsics inline).
template <typename Visit>
PLS4D_TARGET_AVX512 inline void visitNeighboursAvx512(const Inputs<float>& in, const KernelLanes& lanes, int64_t m,
                                                      Visit& visit) {
  const __m512 kx = _mm512_load_ps(lanes.x), ky = _mm512_load_ps(lanes.y), kz = _mm512_load_ps(lanes.z);
  const __m512 extent_sq = _mm512_set1_ps(in.extent * in.extent);
  const __m512 inv_extent = _mm512_set1_ps(1.0f / in.extent), one = _mm512_set1_ps(1.0f);
  const float* q = in.query + m * 3;
  const int64_t* nb = in.neighbors + m * in.h;
  for (int64_t j = 0; j < in.h; ++j) {
    const int64_t s = nb[j];
    if (s >= in.n) continue;  // shadow neighbour: influence 0
    const float* y = in.support + s * 3;
    const __m512 ex = _mm512_sub_ps(_mm512_set1_ps(y[0] - q[0]), kx);
    const __m512 ey = _mm512_sub_ps(_mm512_set1_ps(y[1] - q[1]), ky);
    const __m512 ez = _mm512_sub_ps(_mm512_set1_ps(y[2] - q[2]), kz);
    const __m512 d2 = _mm512_fmadd_ps(ez, ez, _mm512_fmadd_ps(ey, ey, _mm512_mul_ps(ex, ex)));
    const __mmask16 mask = _mm512_cmp_ps_mask(d2, extent_sq, _CMP_LT_OQ);
    if (!mask) continue;
    visit(s, mask, _mm512_fnmadd_ps(_mm512_sqrt_ps(d2), inv_extent, one));
  }
}

// The bit loop over one neighbour's hits: hit(s, kp, w) for every kernel point kp it reaches, w
// the influence in all 16 lanes.
template <typename Hit>
struct EachHit {
  Hit& hit;
  PLS4D_TARGET_AVX512 void operator()(int64_t s, __mmask16 reached, __m512 weight) {
    unsigned mask = reached;
    do {
      const int kp = __builtin_ctz(mask);
      mask &= mask - 1;
      hit(s, kp, _mm512_permutexvar_ps(_mm512_set1_epi32(kp), weight));  // lane kp in all lanes
    } while (mask);
  }
};

// Calls hit(s, kp, w) for every non-zero influence of query m's neighbours: the AVX-512
// counterpart of visitInfluences.
template <typename Hit>
PLS4D_TARGET_AVX512 inline void visitInfluencesAvx512(const Inputs<float>& in, const KernelLanes& lanes, int64_t m,
                                                      Hit& hit) {
  EachHit<Hit> each{hit};
  visitNeighboursAvx512(in, lanes, m, each);
}

// The gather (kScatter false: out = query m's row [K*Cin]) or the scatter (true: out, the
// [N, Cin] accumulator, += the transpose applied to grad_row) of one hit: a Cin-wide axpy.
// A two-pass variant (hits first compressed into a list without branches, then their Cin-wide
// work) measured the same, within noise, so the simpler one stays.
template <bool kScatter>
struct AxpyHit {
  const float* features;
  const float* grad_row;
  float* out;
  int64_t cin;
  PLS4D_TARGET_AVX512 void operator()(int64_t s, int kp, __m512 w) const {
    if constexpr (kScatter) {
      axpyAvx512(w, grad_row + kp * cin, out + s * cin, cin);
    } else {
      axpyAvx512(w, features + s * cin, out + kp * cin, cin);
    }
  }
};

template <bool kScatter>
PLS4D_TARGET_AVX512 void rowAvx512(const Inputs<float>& in, const KernelLanes& lanes, int64_t m,
                                   const float* grad_row, float* out) {
  if constexpr (!kScatter) std::fill(out, out + in.k * in.cin, 0.0f);  // row by row: zeroed in L1
  AxpyHit<kScatter> hit{in.features, grad_row, out, in.cin};
  visitInfluencesAvx512(in, lanes, m, hit);
}

// The row of the bottleneck widths (Cin 4 or 8, K <= 16: the resnet blocks' KPConvs) kept in
// Cin registers of 16 / Cin kernel points each. A neighbour's 16 influences (0 where a kernel
// point is out of reach) are spread over the registers by permutes and added with one FMA per
// register, so there is no loop over the hits, whose trip count the branch predictor missed, and
// no masked store of a segment that the next hit loads again. The same FMAs in the same order as
// rowAvx512 (a zero influence adds 0 * f exactly): the same row, bit for bit. kPadded: fewer
// inputs than kCin (in.cin < kCin), the row's channels past in.cin left at 0.
template <int kCin, bool kPadded>
struct RowAccumulator {
  static_assert(kCin == 4 || kCin == 8, "a register holds whole kernel points");
  const float* features;
  int64_t cin;
  __mmask8 channels;
  __m512i spread[kCin];  // register r, lane l: the influence of kernel point r * 16 / kCin + l / kCin
  __m512* acc;
  PLS4D_TARGET_AVX512 void operator()(int64_t s, __mmask16 reached, __m512 weight) {
    const __m512 w = _mm512_maskz_mov_ps(reached, weight);
    const float* f = features + s * cin;
    __m512 fr;
    if constexpr (kCin == 4) {
      fr = _mm512_broadcast_f32x4(kPadded ? _mm_maskz_loadu_ps(channels, f) : _mm_loadu_ps(f));
    } else {
      fr = _mm512_broadcast_f32x8(kPadded ? _mm256_maskz_loadu_ps(channels, f) : _mm256_loadu_ps(f));
    }
    for (int r = 0; r < kCin; ++r) acc[r] = _mm512_fmadd_ps(_mm512_permutexvar_ps(spread[r], w), fr, acc[r]);
  }
};

template <int kCin, bool kPadded = false>
PLS4D_TARGET_AVX512 inline void accumulateRowAvx512(const Inputs<float>& in, const KernelLanes& lanes, int64_t m,
                                                    __m512 (&acc)[kCin]) {
  RowAccumulator<kCin, kPadded> add{in.features, in.cin, static_cast<__mmask8>((1u << in.cin) - 1u), {}, acc};
  for (int r = 0; r < kCin; ++r) {
    acc[r] = _mm512_setzero_ps();
    alignas(64) int32_t idx[16];
    for (int l = 0; l < 16; ++l) idx[l] = r * (16 / kCin) + l / kCin;
    add.spread[r] = _mm512_load_si512(idx);
  }
  visitNeighboursAvx512(in, lanes, m, add);
}

// The gather row [K*Cin] of query m from accumulateRowAvx512 (training keeps these rows).
template <int kCin>
PLS4D_TARGET_AVX512 void rowInRegistersAvx512(const Inputs<float>& in, const KernelLanes& lanes, int64_t m,
                                              float* out) {
  __m512 acc[kCin];
  accumulateRowAvx512<kCin>(in, lanes, m, acc);
  const int64_t row = in.k * kCin;
  for (int r = 0; r < kCin && 16 * r < row; ++r) {
    const int64_t left = row - 16 * r;
    if (left >= 16) {
      _mm512_storeu_ps(out + 16 * r, acc[r]);
    } else {
      _mm512_mask_storeu_ps(out + 16 * r, static_cast<__mmask16>((1u << left) - 1u), acc[r]);
    }
  }
}

// Inference of the bottlenecks (Cin 4 or 8 -> at most kBottleneckMaxCout outputs): the row stays
// in its registers and each output is its dot product with that output's weights, laid out as
// the row (`wt`: [Cout][Cin registers][16], zero past K). A GEMM of a 60- or 120-wide row into 4
// or 8 outputs ran at 7-19 GFLOP/s and took more time than the gather.
template <int kCin>
PLS4D_TARGET_AVX512 void bottleneckRowAvx512(const Inputs<float>& in, const KernelLanes& lanes, const float* wt,
                                             int64_t cout, int64_t m, float* out) {
  __m512 acc[kCin];
  accumulateRowAvx512<kCin>(in, lanes, m, acc);
  float* o = out + m * cout;
  for (int64_t c = 0; c < cout; ++c) {
    const float* w = wt + c * kCin * 16;
    __m512 sum = _mm512_mul_ps(acc[0], _mm512_loadu_ps(w));
    for (int r = 1; r < kCin; ++r) sum = _mm512_fmadd_ps(acc[r], _mm512_loadu_ps(w + 16 * r), sum);
    o[c] = _mm512_reduce_add_ps(sum);
  }
}

// Inference of the layers with at most 4 inputs and whole registers of outputs (16-64): the row
// accumulated in 4 registers as the bottlenecks' (inputs padded to 4 with zeros), then out[m] =
// sum over (kernel point, input) of row[kp, c] W[kp, c], each row value broadcast against a
// register-wide row of W, in four chains. The first layer (3 -> 16) took 0.68x its share of a
// profile this way against a product per hit (directRowAvx512). `wp`: W as [K, Cin, 16 kRegs].
template <int kRegs>
PLS4D_TARGET_AVX512 void paddedRowAvx512(const Inputs<float>& in, const KernelLanes& lanes, const float* wp,
                                         int64_t cout, int64_t m, float* out) {
  __m512 acc[4];
  accumulateRowAvx512<4, true>(in, lanes, m, acc);
  alignas(64) float row[64];
  for (int r = 0; r < 4; ++r) _mm512_store_ps(row + 16 * r, acc[r]);
  __m512 sum[4][kRegs];
  for (auto& chain : sum) {
    for (int r = 0; r < kRegs; ++r) chain[r] = _mm512_setzero_ps();
  }
  const int64_t cin = in.cin;
  for (int64_t kp = 0; kp < in.k; ++kp) {
    for (int64_t c = 0; c < cin; ++c) {
      const __m512 v = _mm512_set1_ps(row[kp * 4 + c]);
      const float* wk = wp + (kp * cin + c) * 16 * kRegs;
      __m512* chain = sum[kp & 3];
      for (int r = 0; r < kRegs; ++r) chain[r] = _mm512_fmadd_ps(v, _mm512_loadu_ps(wk + 16 * r), chain[r]);
    }
  }
  float* o = out + m * cout;
  for (int r = 0; r < kRegs; ++r) {
    const __m512 total = _mm512_add_ps(_mm512_add_ps(sum[0][r], sum[1][r]), _mm512_add_ps(sum[2][r], sum[3][r]));
    const int64_t left = cout - 16 * r;
    if (left >= 16) {
      _mm512_storeu_ps(o + 16 * r, total);
    } else if (left > 0) {
      _mm512_mask_storeu_ps(o + 16 * r, static_cast<__mmask16>((1u << left) - 1u), total);
    }
  }
}

// One hit of the register path below: acc += w (f[s] W_kp), the channels spread over four sets
// of accumulators (unrolled: the channel count is a template argument, so they stay in
// registers), since one chain of dependent FMAs would wait on each one.
template <int kRegs, int kCin>
struct RegisterHit {
  const float* features;
  const float* wp;
  __m512 acc[4][kRegs];
  PLS4D_TARGET_AVX512 void operator()(int64_t s, int kp, __m512 w) {
    const float* f = features + s * kCin;
    const float* wk = wp + static_cast<int64_t>(kp) * kCin * 16 * kRegs;
#pragma GCC unroll 8
    for (int c = 0; c < kCin; ++c) {
      const __m512 wf = _mm512_mul_ps(w, _mm512_set1_ps(f[c]));
      __m512* set = acc[c & 3];
      for (int r = 0; r < kRegs; ++r) set[r] = _mm512_fmadd_ps(wf, _mm512_loadu_ps(wk + (c * kRegs + r) * 16), set[r]);
    }
  }
};

// Inference of the layers with 5-8 inputs and whole registers of outputs (16 <= Cout <= 64)
// without the gather row: out[m] = sum_h sum_k w_hk (f[y_h] W_k), accumulated in up to four
// registers of Cout lanes. (Up to 4 inputs take paddedRowAvx512, which accumulates the row
// without a loop over the hits.) With few input channels the row's per-hit axpys were a few lanes
// each, stored and read back at once (a masked store does not forward to the next load), and the
// GEMM on a narrow row did little: the first layer took 0.62x its time this way. Fewer outputs
// than a register waste lanes and ran slower than the gather. `wp`: W as [K, Cin, 16 kRegs], zero
// past Cout.
template <int kRegs, int kCin>
PLS4D_TARGET_AVX512 void directRowAvx512(const Inputs<float>& in, const KernelLanes& lanes, const float* wp,
                                         int64_t cout, int64_t m, float* out) {
  RegisterHit<kRegs, kCin> hit{in.features, wp, {}};
  for (auto& set : hit.acc) {
    for (int r = 0; r < kRegs; ++r) set[r] = _mm512_setzero_ps();
  }
  visitInfluencesAvx512(in, lanes, m, hit);
  float* o = out + m * cout;
  for (int r = 0; r < kRegs; ++r) {
    const __m512 sum =
        _mm512_add_ps(_mm512_add_ps(hit.acc[0][r], hit.acc[1][r]), _mm512_add_ps(hit.acc[2][r], hit.acc[3][r]));
    const int64_t left = cout - 16 * r;
    if (left >= 16) {
      _mm512_storeu_ps(o + 16 * r, sum);
    } else if (left > 0) {
      _mm512_mask_storeu_ps(o + 16 * r, static_cast<__mmask16>((1u << left) - 1u), sum);
    }
  }
}

#pragma GCC diagnostic pop

bool cpuHasAvx512() {
  static const bool yes = [] {
    const auto units = detectCpuVectorUnits();  // the same test that picks OpenBLAS's kernels
    return units.avx512 && units.avx2_fma;
  }();
  return yes;
}
#endif

// The row operations of one call in their fastest variant for its inputs: AVX-512 for float
// with K <= 16 where the CPU has it, portable otherwise.
template <typename T>
class RowOps {
 public:
  explicit RowOps(const Inputs<T>& in) : in_(in) {
#ifdef PLS4D_KPCONV_AVX512
    if constexpr (std::is_same_v<T, float>) {
      if (in.k <= 16 && cpuHasAvx512()) lanes_.emplace(in);
    }
#endif
  }

  // row [K*Cin] of query m.
  void gather(int64_t m, T* row) const {
#ifdef PLS4D_KPCONV_AVX512
    if constexpr (std::is_same_v<T, float>) {
      if (lanes_) {
        if (in_.cin == 4) return rowInRegistersAvx512<4>(in_, *lanes_, m, row);
        if (in_.cin == 8) return rowInRegistersAvx512<8>(in_, *lanes_, m, row);
        return rowAvx512<false>(in_, *lanes_, m, nullptr, row);
      }
    }
#endif
    gatherRowPortable(in_, m, row);
  }

  // acc [N, Cin] += the transpose of query m's gather applied to grad_row [K*Cin].
  void scatter(int64_t m, const T* grad_row, T* acc) const {
#ifdef PLS4D_KPCONV_AVX512
    if constexpr (std::is_same_v<T, float>) {
      if (lanes_) return rowAvx512<true>(in_, *lanes_, m, grad_row, acc);
    }
#endif
    scatterRowPortable(in_, m, grad_row, acc);
  }

 private:
  const Inputs<T>& in_;
#ifdef PLS4D_KPCONV_AVX512
  std::optional<KernelLanes> lanes_;
#endif
};

template <typename T>
Inputs<T> inputsOf(const Tensor& q, const Tensor& s, const Tensor& nb, const Tensor& f, const Tensor& kp,
                   double extent) {
  return {q.data_ptr<T>(),
          s.data_ptr<T>(),
          nb.data_ptr<int64_t>(),
          f.data_ptr<T>(),
          kp.data_ptr<T>(),
          s.size(0),
          nb.size(1),
          kp.size(0),
          f.size(1),
          static_cast<T>(extent)};
}

// Queries per block: each thread gathers a [rows, K*Cin] block of about 512 KB, which stays in
// its L2 (2 MB here) for the block GEMM that follows, so nothing of size M x K x Cin goes through
// memory unless the forward buffer is kept.
int64_t blockRows(int64_t kc) {
  return std::clamp<int64_t>((int64_t{512} << 10) / (8 * std::max<int64_t>(kc, 1)), 16, 256);
}

// Runs body(thread, begin, end) over the queries, split into one contiguous range per thread
// and then into blocks of blockRows.
template <typename Body>
void forEachBlock(int64_t m, int64_t rows, Body&& body) {
  at::parallel_for(0, m, kGrain, [&](int64_t b0, int64_t b1) {
    const int thread = at::get_thread_num();
    for (int64_t begin = b0; begin < b1; begin += rows) body(thread, begin, std::min(b1, begin + rows));
  });
}

#ifdef PLS4D_KPCONV_AVX512
// Rows [b0, b1) of paddedRowAvx512 (up to 4 inputs) or of directRowAvx512 (5-8), the template
// arguments picked from regs and cin.
template <int kRegs, int kCin = 5>
void directRowsOf(int64_t cin, const Inputs<float>& in, const KernelLanes& lanes, const float* wp, int64_t cout,
                  int64_t b0, int64_t b1, float* o) {
  if (cin <= 4) {
    for (int64_t i = b0; i < b1; ++i) paddedRowAvx512<kRegs>(in, lanes, wp, cout, i, o);
    return;
  }
  if constexpr (kCin < kDirectMaxCin) {
    if (cin != kCin) return directRowsOf<kRegs, kCin + 1>(cin, in, lanes, wp, cout, b0, b1, o);
  }
  for (int64_t i = b0; i < b1; ++i) directRowAvx512<kRegs, kCin>(in, lanes, wp, cout, i, o);
}

void directRows(int regs, int64_t cin, const Inputs<float>& in, const KernelLanes& lanes, const float* wp,
                int64_t cout, int64_t b0, int64_t b1, float* o) {
  switch (regs) {
    case 1: return directRowsOf<1>(cin, in, lanes, wp, cout, b0, b1, o);
    case 2: return directRowsOf<2>(cin, in, lanes, wp, cout, b0, b1, o);
    case 3: return directRowsOf<3>(cin, in, lanes, wp, cout, b0, b1, o);
    default: return directRowsOf<4>(cin, in, lanes, wp, cout, b0, b1, o);
  }
}

// The narrow layers' inference (directRowAvx512): W padded to whole registers once per call.
void directForward(const Tensor& q, const Tensor& s, const Tensor& nb, const Tensor& f, const Tensor& kp,
                   const Tensor& w, double extent, Tensor& out) {
  const int64_t m = q.size(0), k = kp.size(0), cin = f.size(1), cout = w.size(2);
  const int regs = static_cast<int>((cout + 15) / 16);
  const int64_t width = 16 * regs;
  std::vector<float> padded(static_cast<std::size_t>(k * cin * width), 0.0f);
  const float* w0 = w.data_ptr<float>();
  for (int64_t r = 0; r < k * cin; ++r) std::copy(w0 + r * cout, w0 + (r + 1) * cout, padded.begin() + r * width);
  const auto in = inputsOf<float>(q, s, nb, f, kp, extent);
  const KernelLanes lanes(in);
  float* o = out.data_ptr<float>();
  const float* wp = padded.data();
  at::parallel_for(0, m, kGrain, [&](int64_t b0, int64_t b1) {
    directRows(regs, cin, in, lanes, wp, cout, b0, b1, o);
  });
}

// The bottlenecks' inference (bottleneckRowAvx512): W laid out as the registers' rows once per call.
void bottleneckForward(const Tensor& q, const Tensor& s, const Tensor& nb, const Tensor& f, const Tensor& kp,
                       const Tensor& w, double extent, Tensor& out) {
  const int64_t m = q.size(0), k = kp.size(0), cin = f.size(1), cout = w.size(2);
  const int64_t per_reg = 16 / cin;
  std::vector<float> wt(static_cast<std::size_t>(cout * cin * 16), 0.0f);
  const float* w0 = w.data_ptr<float>();
  for (int64_t c = 0; c < cout; ++c) {
    for (int64_t r = 0; r < cin; ++r) {
      for (int64_t l = 0; l < 16; ++l) {
        const int64_t kernel = r * per_reg + l / cin, channel = l % cin;
        if (kernel < k) wt[static_cast<std::size_t>((c * cin + r) * 16 + l)] = w0[(kernel * cin + channel) * cout + c];
      }
    }
  }
  const auto in = inputsOf<float>(q, s, nb, f, kp, extent);
  const KernelLanes lanes(in);
  float* o = out.data_ptr<float>();
  const float* wp = wt.data();
  at::parallel_for(0, m, kGrain, [&](int64_t b0, int64_t b1) {
    for (int64_t i = b0; i < b1; ++i) {
      if (cin == 4) {
        bottleneckRowAvx512<4>(in, lanes, wp, cout, i, o);
      } else {
        bottleneckRowAvx512<8>(in, lanes, wp, cout, i, o);
      }
    }
  });
}
#endif

// Forward: per block, gather then out[block] = buf W (W as [K*Cin, Cout]). With keep_buffer the
// whole [M, K*Cin] buffer is returned for the weight gradient (1/H of what the gather
// formulation forms; recomputing it in backward instead cost a quarter of the backward time).
std::pair<Tensor, Tensor> fusedForward(const Tensor& q, const Tensor& s, const Tensor& nb, const Tensor& f,
                                       const Tensor& kp, const Tensor& w, double extent, bool keep_buffer) {
  const int64_t m = q.size(0), k = kp.size(0), cin = f.size(1), cout = w.size(2), kc = k * cin;
  Tensor out = torch::empty({m, cout}, f.options());
  if (m == 0) return {out, Tensor()};
  const int64_t rows = blockRows(kc);
#ifdef PLS4D_KPCONV_AVX512
  if (!keep_buffer && f.scalar_type() == torch::kFloat && cin <= kDirectMaxCin && cout >= 16 && cout <= 64 && k <= 16 &&
      cpuHasAvx512()) {
    directForward(q, s, nb, f, kp, w, extent, out);
    return {out, Tensor()};
  }
  if (!keep_buffer && f.scalar_type() == torch::kFloat && (cin == 4 || cin == 8) && cout <= kBottleneckMaxCout &&
      k <= 16 && cpuHasAvx512()) {
    bottleneckForward(q, s, nb, f, kp, w, extent, out);
    return {out, Tensor()};
  }
#endif
  Tensor kept = keep_buffer ? torch::empty({m, kc}, f.options()) : Tensor();
  Tensor scratch = keep_buffer ? Tensor() : torch::empty({at::get_num_threads(), rows, kc}, f.options());
  AT_DISPATCH_FLOATING_TYPES(f.scalar_type(), "kpconv_forward", [&] {
    const auto in = inputsOf<scalar_t>(q, s, nb, f, kp, extent);
    const scalar_t* w2 = w.data_ptr<scalar_t>();
    scalar_t* o = out.data_ptr<scalar_t>();
    const RowOps<scalar_t> ops(in);
    forEachBlock(m, rows, [&](int thread, int64_t begin, int64_t end) {
      scalar_t* buf = keep_buffer ? kept.data_ptr<scalar_t>() + begin * kc
                                  : scratch.data_ptr<scalar_t>() + thread * rows * kc;
      for (int64_t i = begin; i < end; ++i) ops.gather(i, buf + (i - begin) * kc);
      detail::blockGemm(false, false, end - begin, cout, kc, buf, kc, w2, cout, scalar_t(0), o + begin * cout, cout);
    });
  });
  return {out, kept};
}

// Backward, per block in one pass: grad_W += buf^T grad_out (the kept forward buffer), and
// grad_buf = grad_out W^T into an L2-resident block that is scattered back through the
// recomputed influences. grad_W and grad_features accumulate per thread (queries share support
// points), summed at the end.
std::pair<Tensor, Tensor> fusedBackward(const Tensor& q, const Tensor& s, const Tensor& nb, const Tensor& f,
                                        const Tensor& kp, const Tensor& w, double extent, const Tensor& grad_out,
                                        const Tensor& kept_buffer, bool want_features, bool want_weights) {
  const int64_t m = q.size(0), n = s.size(0), k = kp.size(0), cin = f.size(1), cout = w.size(2), kc = k * cin;
  TORCH_CHECK(!want_weights || kept_buffer.defined(),
              "kpconv backward: weights need a gradient but no forward buffer was kept");
  const int64_t threads = at::get_num_threads(), rows = blockRows(kc);
  Tensor grad_w_acc = want_weights ? torch::zeros({threads, kc, cout}, f.options()) : Tensor();
  Tensor grad_f_acc = want_features ? torch::zeros({threads, n, cin}, f.options()) : Tensor();
  Tensor scratch = want_features ? torch::empty({threads, rows, kc}, f.options()) : Tensor();
  if (m > 0 && (want_features || want_weights)) {
    AT_DISPATCH_FLOATING_TYPES(f.scalar_type(), "kpconv_backward", [&] {
      const auto in = inputsOf<scalar_t>(q, s, nb, f, kp, extent);
      const scalar_t* w2 = w.data_ptr<scalar_t>();
      const scalar_t* g = grad_out.data_ptr<scalar_t>();
      const RowOps<scalar_t> ops(in);
      forEachBlock(m, rows, [&](int thread, int64_t begin, int64_t end) {
        const int64_t r = end - begin;
        if (want_weights) {
          detail::blockGemm(true, false, kc, cout, r, kept_buffer.data_ptr<scalar_t>() + begin * kc, kc,
                            g + begin * cout, cout, scalar_t(1), grad_w_acc.data_ptr<scalar_t>() + thread * kc * cout,
                            cout);
        }
        if (want_features) {
          scalar_t* grad_buf = scratch.data_ptr<scalar_t>() + thread * rows * kc;
          detail::blockGemm(false, true, r, kc, cout, g + begin * cout, cout, w2, cout, scalar_t(0), grad_buf, kc);
          scalar_t* acc = grad_f_acc.data_ptr<scalar_t>() + thread * n * cin;
          for (int64_t i = begin; i < end; ++i) ops.scatter(i, grad_buf + (i - begin) * kc, acc);
        }
      });
    });
  }
  return {want_features ? grad_f_acc.sum(0) : Tensor(), want_weights ? grad_w_acc.sum(0).view({k, cin, cout}) : Tensor()};
}

class KPConvFunction : public torch::autograd::Function<KPConvFunction> {
 public:
  static Tensor forward(AutogradContext* ctx, const Tensor& query, const Tensor& support, const Tensor& neighbors,
                        const Tensor& features, const Tensor& kernel_points, const Tensor& weights, double extent,
                        bool keep_buffer) {
    auto [out, buffer] = fusedForward(query, support, neighbors, features, kernel_points, weights, extent, keep_buffer);
    ctx->save_for_backward({query, support, neighbors, features, kernel_points, weights, buffer});
    ctx->saved_data["extent"] = extent;
    return out;
  }

  static variable_list backward(AutogradContext* ctx, variable_list grad_outputs) {
    const auto saved = ctx->get_saved_variables();
    const double extent = ctx->saved_data["extent"].toDouble();
    auto [grad_f, grad_w] =
        fusedBackward(saved[0], saved[1], saved[2], saved[3], saved[4], saved[5], extent, grad_outputs[0].contiguous(),
                      saved[6], ctx->needs_input_grad(3), ctx->needs_input_grad(5));
    // No gradient for the geometry (rigid kernel, fixed points), as in the reference.
    return {Tensor(), Tensor(), Tensor(), grad_f, Tensor(), grad_w, Tensor(), Tensor()};
  }
};

}  // namespace

int fusedLoopThreads() {
  std::vector<char> ran(static_cast<std::size_t>(at::get_num_threads()), 0);
  forEachBlock(int64_t{64} * kGrain * static_cast<int64_t>(ran.size()), kGrain,
               [&](int thread, int64_t, int64_t) { ran[static_cast<std::size_t>(thread)] = 1; });
  return static_cast<int>(std::count(ran.begin(), ran.end(), 1));
}

Tensor kpconv(const Tensor& query, const Tensor& support, const Tensor& neighbors, const Tensor& features,
              const Tensor& kernel_points, const Tensor& weights, double extent) {
  validate(query, support, neighbors, features, kernel_points, weights, extent);
  if (!features.device().is_cpu()) {
    return kpconvNaive(query, support, neighbors, features, kernel_points, weights, extent);
  }
  // Inside forward autograd has turned grad mode off: decide here whether a backward will need
  // the buffer (not in inference, where the parameters still require grad).
  const bool keep_buffer = torch::GradMode::is_enabled() && weights.requires_grad();
  return KPConvFunction::apply(query.contiguous(), support.contiguous(), neighbors.contiguous(), features.contiguous(),
                               kernel_points.contiguous(), weights.contiguous(), extent, keep_buffer);
}

Tensor kpconvNaive(const Tensor& query, const Tensor& support, const Tensor& neighbors, const Tensor& features,
                   const Tensor& kernel_points, const Tensor& weights, double extent) {
  validate(query, support, neighbors, features, kernel_points, weights, extent);
  const int64_t m = query.size(0), h = neighbors.size(1), k = kernel_points.size(0), cin = features.size(1);
  const auto flat = neighbors.reshape({-1});
  // The reference's shadow point lies far away, so its influence is 0; its feature row is 0.
  const Tensor support_pad = torch::cat({support, torch::full({1, 3}, 1e6, support.options())}, 0);
  const Tensor rel = support_pad.index_select(0, flat).view({m, h, 3}) - query.unsqueeze(1);
  const Tensor diff = rel.unsqueeze(2) - kernel_points.view({1, 1, k, 3});                    // [M,H,K,3]
  const Tensor influence = torch::clamp_min(1.0 - diff.pow(2).sum(-1).sqrt() / extent, 0.0);  // [M,H,K]
  const Tensor features_pad = torch::cat({features, torch::zeros({1, cin}, features.options())}, 0);
  const Tensor gathered = features_pad.index_select(0, flat).view({m, h, cin});  // [M,H,Cin]
  const Tensor weighted = torch::matmul(influence.transpose(1, 2), gathered);    // [M,K,Cin]
  return torch::matmul(weighted.permute({1, 0, 2}), weights).sum(0);             // [M,Cout]
}

}  // namespace pls4d::model
