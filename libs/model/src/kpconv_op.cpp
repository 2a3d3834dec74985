#include "pls4d/model/kpconv_op.hpp"

#include <ATen/Parallel.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <type_traits>
#include <utility>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

#include "pls4d/core/error.hpp"
#include "pls4d/model/blas_kernels.hpp"

namespace pls4d::model {
namespace {

using torch::Tensor;
using torch::autograd::AutogradContext;
using torch::autograd::variable_list;

// Queries per parallel task: enough work per task (about 0.1 ms) to hide the scheduling.
constexpr int64_t kGrain = 64;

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
template <typename Fn>
PLS4D_TARGET_AVX512 void visitInfluencesAvx512(const Inputs<float>& in, const KernelLanes& lanes, int64_t m, Fn&& fn) {
  const __m512 kx = _mm512_load_ps(lanes.x), ky = _mm512_load_ps(lanes.y), kz = _mm512_load_ps(lanes.z);
  const __m512 extent_sq = _mm512_set1_ps(in.extent * in.extent);
  const __m512 inv_extent = _mm512_set1_ps(1.0f / in.extent), one = _mm512_set1_ps(1.0f);
  alignas(64) float weight[16];
  const float* q = in.query + m * 3;
  const int64_t* nb = in.neighbors + m * in.h;
  for (int64_t j = 0; j < in.h; ++j) {
    const int64_t s = nb[j];
    if (s >= in.n) continue;
    const float* y = in.support + s * 3;
    const __m512 ex = _mm512_sub_ps(_mm512_set1_ps(y[0] - q[0]), kx);
    const __m512 ey = _mm512_sub_ps(_mm512_set1_ps(y[1] - q[1]), ky);
    const __m512 ez = _mm512_sub_ps(_mm512_set1_ps(y[2] - q[2]), kz);
    const __m512 d2 = _mm512_fmadd_ps(ez, ez, _mm512_fmadd_ps(ey, ey, _mm512_mul_ps(ex, ex)));
    unsigned mask = _mm512_cmp_ps_mask(d2, extent_sq, _CMP_LT_OQ);
    if (!mask) continue;
    _mm512_store_ps(weight, _mm512_fnmadd_ps(_mm512_sqrt_ps(d2), inv_extent, one));
    do {
      const int kp = __builtin_ctz(mask);
      mask &= mask - 1;
      fn(s, static_cast<int64_t>(kp), weight[kp]);
    } while (mask);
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

// Runs body(visit) with visit(m, fn) the fastest influence visitor for these inputs. The bodies'
// Cin-wide loops are inlined into the AVX-512 visitor and vectorised for it.
template <typename T, typename Body>
void withVisitor(const Inputs<T>& in, Body&& body) {
#ifdef PLS4D_KPCONV_AVX512
  if constexpr (std::is_same_v<T, float>) {
    if (in.k <= 16 && cpuHasAvx512()) {
      const KernelLanes lanes(in);
      body([&](int64_t m, auto&& fn) { visitInfluencesAvx512(in, lanes, m, fn); });
      return;
    }
  }
#endif
  body([&](int64_t m, auto&& fn) { visitInfluences(in, m, fn); });
}

// buf [end - begin, K*Cin] = sum_h influence(h,k) * features[nb(h)] for queries [begin, end)
// (paper Eq. 1 before the weight product), block by block in parallel.
template <typename T>
void gatherRows(const Inputs<T>& in, int64_t begin, int64_t end, T* buf) {
  const int64_t kc = in.k * in.cin, cin = in.cin;
  withVisitor(in, [&](auto&& visit) {
    at::parallel_for(begin, end, kGrain, [&](int64_t b0, int64_t b1) {
      for (int64_t m = b0; m < b1; ++m) {
        T* row = buf + (m - begin) * kc;
        std::fill(row, row + kc, T(0));  // row by row: zeroed in L1, written back once
        visit(m, [&](int64_t s, int64_t kp, T w) {
          const T* f = in.features + s * cin;
          T* out = row + kp * cin;
          for (int64_t c = 0; c < cin; ++c) out[c] += w * f[c];
        });
      }
    });
  });
}

// grad_features[nb(h)] += influence(h,k) * grad_buf[m, k] for queries [begin, end), into one
// [N, Cin] accumulator per thread (queries share support points).
template <typename T>
void scatterRows(const Inputs<T>& in, int64_t begin, int64_t end, const T* grad_buf, T* grad_f_acc) {
  const int64_t kc = in.k * in.cin, cin = in.cin;
  withVisitor(in, [&](auto&& visit) {
    at::parallel_for(begin, end, kGrain, [&](int64_t b0, int64_t b1) {
      T* acc = grad_f_acc + at::get_thread_num() * in.n * cin;
      for (int64_t m = b0; m < b1; ++m) {
        const T* row = grad_buf + (m - begin) * kc;
        visit(m, [&](int64_t s, int64_t kp, T w) {
          const T* src = row + kp * cin;
          T* dst = acc + s * cin;
          for (int64_t c = 0; c < cin; ++c) dst[c] += w * src[c];
        });
      }
    });
  });
}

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

// Queries per chunk: the [chunk, K*Cin] buffer stays about 8 MB. The gather runs in parallel over
// the chunk, then one BLAS GEMM over the whole chunk uses all threads. (BLAS calls from inside
// at::parallel_for ran one at a time here: the first version's per-block GEMMs did not scale.)
int64_t chunkRows(int64_t m, int64_t kc) {
  const int64_t rows = std::max<int64_t>(kGrain, (int64_t{8} << 20) / (4 * std::max<int64_t>(kc, 1)));
  return std::min(m, rows);
}

// Forward, chunk by chunk. With keep_buffer the whole [M, K*Cin] buffer is returned too, for the
// weight gradient (M x K x Cin: 1/H of what the gather formulation forms; recomputing it in
// backward instead cost a quarter of the backward time at 64 channels).
std::pair<Tensor, Tensor> fusedForward(const Tensor& q, const Tensor& s, const Tensor& nb, const Tensor& f,
                                       const Tensor& kp, const Tensor& w, double extent, bool keep_buffer) {
  const int64_t m = q.size(0), k = kp.size(0), cin = f.size(1), cout = w.size(2);
  Tensor out = torch::empty({m, cout}, f.options());
  if (m == 0) return {out, Tensor()};
  const Tensor w2 = w.reshape({k * cin, cout});
  const int64_t chunk = chunkRows(m, k * cin);
  Tensor buf = torch::empty({keep_buffer ? m : chunk, k * cin}, f.options());
  AT_DISPATCH_FLOATING_TYPES(f.scalar_type(), "kpconv_forward", [&] {
    const auto in = inputsOf<scalar_t>(q, s, nb, f, kp, extent);
    for (int64_t begin = 0; begin < m; begin += chunk) {
      const int64_t rows = std::min(chunk, m - begin);
      Tensor b = buf.narrow(0, keep_buffer ? begin : 0, rows);
      gatherRows<scalar_t>(in, begin, begin + rows, b.data_ptr<scalar_t>());
      Tensor dst = out.narrow(0, begin, rows);
      at::mm_out(dst, b, w2);
    }
  });
  return {out, keep_buffer ? buf : Tensor()};
}

// Backward: grad_W = buf^T grad_out with the forward's buffer (kept whenever the weights need a
// gradient), grad_buf = grad_out W^T chunk by chunk, scattered back through the recomputed
// influences into one [N, Cin] accumulator per thread (queries share support points).
std::pair<Tensor, Tensor> fusedBackward(const Tensor& q, const Tensor& s, const Tensor& nb, const Tensor& f,
                                        const Tensor& kp, const Tensor& w, double extent, const Tensor& grad_out,
                                        const Tensor& kept_buffer, bool want_features, bool want_weights) {
  const int64_t m = q.size(0), n = s.size(0), k = kp.size(0), cin = f.size(1), cout = w.size(2);
  Tensor grad_w, grad_f;
  if (want_weights) {
    TORCH_CHECK(kept_buffer.defined(), "kpconv backward: weights need a gradient but no forward buffer was kept");
    grad_w = torch::mm(kept_buffer.t(), grad_out).view({k, cin, cout});
  }
  if (want_features) {
    const int64_t threads = at::get_num_threads();
    const Tensor w2t = w.reshape({k * cin, cout}).t();
    Tensor grad_f_acc = torch::zeros({threads, n, cin}, f.options());
    const int64_t chunk = std::max<int64_t>(1, chunkRows(m, k * cin));
    Tensor buf = torch::empty({chunk, k * cin}, f.options());
    AT_DISPATCH_FLOATING_TYPES(f.scalar_type(), "kpconv_backward", [&] {
      const auto in = inputsOf<scalar_t>(q, s, nb, f, kp, extent);
      for (int64_t begin = 0; begin < m; begin += chunk) {
        const int64_t rows = std::min(chunk, m - begin);
        Tensor grad_buf = buf.narrow(0, 0, rows);
        at::mm_out(grad_buf, grad_out.narrow(0, begin, rows), w2t);
        scatterRows<scalar_t>(in, begin, begin + rows, grad_buf.data_ptr<scalar_t>(), grad_f_acc.data_ptr<scalar_t>());
      }
    });
    grad_f = grad_f_acc.sum(0);
  }
  return {grad_f, grad_w};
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
