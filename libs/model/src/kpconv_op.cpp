#include "pls4d/model/kpconv_op.hpp"

#include <ATen/Parallel.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "pls4d/core/error.hpp"

namespace pls4d::model {
namespace {

using torch::Tensor;
using torch::autograd::AutogradContext;
using torch::autograd::variable_list;

// Queries per block: the [block, K*Cin] buffer (15 x 64 channels: 480 KB) stays in L2 and the
// block GEMM is still large enough for OpenBLAS to run near peak.
constexpr int64_t kBlock = 128;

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
  for (const auto& [t, name] : {std::pair{&query, "query"}, std::pair{&support, "support"},
                                std::pair{&kernel_points, "kernel_points"}}) {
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

// One non-zero influence: query row (local to the block), support point, kernel point, weight.
template <typename T>
struct Influence {
  int32_t row;
  int32_t kernel;
  int64_t support;
  T weight;
};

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

// Fills buf [rows, K*Cin] with sum_h influence(h,k) * features[nb(h)] for queries [begin, end)
// (paper Eq. 1 before the weight product) and, if wanted, records the non-zero influences.
// A neighbour is near few of the K kernel points (extent 1.2 grid vs kernel radius 1.65 grid),
// so only those rows get the Cin-wide axpy; nothing of size M x H x K x Cin is formed.
template <typename T>
void gatherBlock(const Inputs<T>& in, int64_t begin, int64_t end, T* buf, std::vector<Influence<T>>* record) {
  const int64_t kc = in.k * in.cin;
  std::fill(buf, buf + (end - begin) * kc, T(0));
  const T inv_extent = T(1) / in.extent;
  const T extent_sq = in.extent * in.extent;
  for (int64_t m = begin; m < end; ++m) {
    const T* q = in.query + m * 3;
    T* row = buf + (m - begin) * kc;
    for (int64_t j = 0; j < in.h; ++j) {
      const int64_t s = in.neighbors[m * in.h + j];
      if (s >= in.n) continue;  // shadow neighbour: influence 0
      const T dx = in.support[s * 3] - q[0], dy = in.support[s * 3 + 1] - q[1], dz = in.support[s * 3 + 2] - q[2];
      const T* f = in.features + s * in.cin;
      for (int64_t kp = 0; kp < in.k; ++kp) {
        const T ex = dx - in.kernel[kp * 3], ey = dy - in.kernel[kp * 3 + 1], ez = dz - in.kernel[kp * 3 + 2];
        const T d2 = ex * ex + ey * ey + ez * ez;
        if (d2 >= extent_sq) continue;
        const T w = T(1) - std::sqrt(d2) * inv_extent;
        T* out = row + kp * in.cin;
        for (int64_t c = 0; c < in.cin; ++c) out[c] += w * f[c];
        if (record) record->push_back({static_cast<int32_t>(m - begin), static_cast<int32_t>(kp), s, w});
      }
    }
  }
}

template <typename T>
Inputs<T> inputsOf(const Tensor& q, const Tensor& s, const Tensor& nb, const Tensor& f, const Tensor& kp,
                   double extent) {
  return {q.data_ptr<T>(), s.data_ptr<T>(), nb.data_ptr<int64_t>(), f.data_ptr<T>(), kp.data_ptr<T>(),
          s.size(0),       nb.size(1),      kp.size(0),             f.size(1),       static_cast<T>(extent)};
}

Tensor fusedForward(const Tensor& q, const Tensor& s, const Tensor& nb, const Tensor& f, const Tensor& kp,
                    const Tensor& w, double extent) {
  const int64_t m = q.size(0), k = kp.size(0), cin = f.size(1), cout = w.size(2);
  Tensor out = torch::empty({m, cout}, f.options());
  const Tensor w2 = w.reshape({k * cin, cout});
  const int64_t blocks = (m + kBlock - 1) / kBlock;
  AT_DISPATCH_FLOATING_TYPES(f.scalar_type(), "kpconv_forward", [&] {
    const auto in = inputsOf<scalar_t>(q, s, nb, f, kp, extent);
    at::parallel_for(0, blocks, 1, [&](int64_t b0, int64_t b1) {
      Tensor buf = torch::empty({kBlock, k * cin}, f.options());
      for (int64_t b = b0; b < b1; ++b) {
        const int64_t begin = b * kBlock, end = std::min(m, begin + kBlock);
        gatherBlock<scalar_t>(in, begin, end, buf.data_ptr<scalar_t>(), nullptr);
        Tensor dst = out.narrow(0, begin, end - begin);
        // Inside parallel_for the BLAS call runs on this thread only: blocks are the parallelism.
        at::mm_out(dst, buf.narrow(0, 0, end - begin), w2);
      }
    });
  });
  return out;
}

// Backward, block by block: the buffer is recomputed (cheaper than keeping M x K x Cin alive
// between passes), grad_W += buf^T grad_out, grad_buf = grad_out W^T, scattered back through the
// recorded influences. Per-thread accumulators avoid races on shared support points.
std::pair<Tensor, Tensor> fusedBackward(const Tensor& q, const Tensor& s, const Tensor& nb, const Tensor& f,
                                        const Tensor& kp, const Tensor& w, double extent, const Tensor& grad_out,
                                        bool want_features, bool want_weights) {
  const int64_t m = q.size(0), n = s.size(0), k = kp.size(0), cin = f.size(1), cout = w.size(2);
  const int64_t threads = at::get_num_threads();
  const Tensor w2t = w.reshape({k * cin, cout}).t();
  Tensor grad_f_acc = want_features ? torch::zeros({threads, n, cin}, f.options()) : Tensor();
  Tensor grad_w_acc = want_weights ? torch::zeros({threads, k * cin, cout}, f.options()) : Tensor();
  const int64_t blocks = (m + kBlock - 1) / kBlock;
  AT_DISPATCH_FLOATING_TYPES(f.scalar_type(), "kpconv_backward", [&] {
    const auto in = inputsOf<scalar_t>(q, s, nb, f, kp, extent);
    at::parallel_for(0, blocks, 1, [&](int64_t b0, int64_t b1) {
      const int64_t t = at::get_thread_num();
      Tensor buf = torch::empty({kBlock, k * cin}, f.options());
      Tensor grad_buf = torch::empty({kBlock, k * cin}, f.options());
      Tensor gw = want_weights ? grad_w_acc[t] : Tensor();
      scalar_t* gf = want_features ? grad_f_acc[t].data_ptr<scalar_t>() : nullptr;
      std::vector<Influence<scalar_t>> influences;
      for (int64_t b = b0; b < b1; ++b) {
        const int64_t begin = b * kBlock, end = std::min(m, begin + kBlock), rows = end - begin;
        influences.clear();
        gatherBlock<scalar_t>(in, begin, end, buf.data_ptr<scalar_t>(), want_features ? &influences : nullptr);
        const Tensor g = grad_out.narrow(0, begin, rows);
        if (want_weights) gw.addmm_(buf.narrow(0, 0, rows).t(), g);
        if (want_features) {
          Tensor gb = grad_buf.narrow(0, 0, rows);
          at::mm_out(gb, g, w2t);
          const scalar_t* gbp = gb.data_ptr<scalar_t>();
          for (const auto& inf : influences) {
            const scalar_t* src = gbp + inf.row * k * cin + inf.kernel * cin;
            scalar_t* dst = gf + inf.support * cin;
            for (int64_t c = 0; c < cin; ++c) dst[c] += inf.weight * src[c];
          }
        }
      }
    });
  });
  Tensor grad_f = want_features ? grad_f_acc.sum(0) : Tensor();
  Tensor grad_w = want_weights ? grad_w_acc.sum(0).view({k, cin, cout}) : Tensor();
  return {grad_f, grad_w};
}

class KPConvFunction : public torch::autograd::Function<KPConvFunction> {
 public:
  static Tensor forward(AutogradContext* ctx, const Tensor& query, const Tensor& support, const Tensor& neighbors,
                        const Tensor& features, const Tensor& kernel_points, const Tensor& weights, double extent) {
    ctx->save_for_backward({query, support, neighbors, features, kernel_points, weights});
    ctx->saved_data["extent"] = extent;
    return fusedForward(query, support, neighbors, features, kernel_points, weights, extent);
  }

  static variable_list backward(AutogradContext* ctx, variable_list grad_outputs) {
    const auto saved = ctx->get_saved_variables();
    const double extent = ctx->saved_data["extent"].toDouble();
    auto [grad_f, grad_w] =
        fusedBackward(saved[0], saved[1], saved[2], saved[3], saved[4], saved[5], extent,
                      grad_outputs[0].contiguous(), ctx->needs_input_grad(3), ctx->needs_input_grad(5));
    // No gradient for the geometry (rigid kernel, fixed points), as in the reference.
    return {Tensor(), Tensor(), Tensor(), grad_f, Tensor(), grad_w, Tensor()};
  }
};

}  // namespace

Tensor kpconv(const Tensor& query, const Tensor& support, const Tensor& neighbors, const Tensor& features,
              const Tensor& kernel_points, const Tensor& weights, double extent) {
  validate(query, support, neighbors, features, kernel_points, weights, extent);
  if (!features.device().is_cpu()) {
    return kpconvNaive(query, support, neighbors, features, kernel_points, weights, extent);
  }
  return KPConvFunction::apply(query.contiguous(), support.contiguous(), neighbors.contiguous(),
                               features.contiguous(), kernel_points.contiguous(), weights.contiguous(), extent);
}

Tensor kpconvNaive(const Tensor& query, const Tensor& support, const Tensor& neighbors, const Tensor& features,
                   const Tensor& kernel_points, const Tensor& weights, double extent) {
  validate(query, support, neighbors, features, kernel_points, weights, extent);
  const int64_t m = query.size(0), h = neighbors.size(1), k = kernel_points.size(0), cin = features.size(1);
  const auto flat = neighbors.reshape({-1});
  // The reference's shadow point lies far away, so its influence is 0; its feature row is 0.
  const Tensor support_pad = torch::cat({support, torch::full({1, 3}, 1e6, support.options())}, 0);
  const Tensor rel = support_pad.index_select(0, flat).view({m, h, 3}) - query.unsqueeze(1);
  const Tensor diff = rel.unsqueeze(2) - kernel_points.view({1, 1, k, 3});            // [M,H,K,3]
  const Tensor influence = torch::clamp_min(1.0 - diff.pow(2).sum(-1).sqrt() / extent, 0.0);  // [M,H,K]
  const Tensor features_pad = torch::cat({features, torch::zeros({1, cin}, features.options())}, 0);
  const Tensor gathered = features_pad.index_select(0, flat).view({m, h, cin});   // [M,H,Cin]
  const Tensor weighted = torch::matmul(influence.transpose(1, 2), gathered);      // [M,K,Cin]
  return torch::matmul(weighted.permute({1, 0, 2}), weights).sum(0);               // [M,Cout]
}

}  // namespace pls4d::model
