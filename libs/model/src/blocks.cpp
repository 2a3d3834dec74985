#include "pls4d/model/blocks.hpp"

#include <ATen/Parallel.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "block_gemm.hpp"
#include "pls4d/core/error.hpp"
#include "pls4d/model/kernel_points.hpp"
#include "pls4d/model/kpconv_op.hpp"

namespace pls4d::model {
namespace {

// Kernel points sit on a sphere of about 0.66 x the convolution radius (as in the KPConv reference code).
constexpr double kKernelSphere = 0.66;

torch::nn::BatchNorm1d batchNorm(int channels, const BlockOptions& o) {
  return torch::nn::BatchNorm1d(torch::nn::BatchNorm1dOptions(channels).momentum(o.bn_momentum));
}

torch::Tensor withShadowRow(const torch::Tensor& x) { return torch::cat({x, torch::zeros({1, x.size(1)}, x.options())}, 0); }

// Inference's max pooling on the CPU: each query's channel-wise maximum over its neighbours'
// rows of x, a padding index (x's row count) reading as the zero shadow row. The same values as
// gathering [M, H, C] and taking amax, without writing and reading back that tensor (18 MB at
// level 0 of a real volume, where the gather and amax were 10% of the forward).
torch::Tensor gatherMax(const torch::Tensor& x, const torch::Tensor& neighbors) {
  const auto xc = x.contiguous();
  const auto nb = neighbors.contiguous();
  const int64_t n = xc.size(0), c = xc.size(1), m = nb.size(0), h = nb.size(1);
  if (m > 0 && (nb.min().item<int64_t>() < 0 || nb.max().item<int64_t>() > n))
    throw Error(ErrorCode::kInvalidArgument, "maxPool: neighbors", "an index outside [0, " + std::to_string(n) + "]");
  auto out = torch::empty({m, c}, xc.options());
  const float* xp = xc.data_ptr<float>();
  const int64_t* np = nb.data_ptr<int64_t>();
  float* op = out.data_ptr<float>();
  const std::vector<float> zeros(static_cast<std::size_t>(c), 0.0f);
  at::parallel_for(0, m, 256, [&](int64_t begin, int64_t end) {
    for (int64_t q = begin; q < end; ++q) {
      float* o = op + q * c;
      const int64_t* row = np + q * h;
      for (int64_t k = 0; k < h; ++k) {
        const int64_t idx = row[k];
        const float* src = idx < n ? xp + idx * c : zeros.data();
        if (k == 0) {
          std::copy_n(src, c, o);
        } else {
          for (int64_t ch = 0; ch < c; ++ch) o[ch] = std::max(o[ch], src[ch]);
        }
      }
    }
  });
  return out;
}

// y = act(y + t) over n floats, as vector loops (with the ternary's branch the compiler left the
// loop scalar, 10% of an inference). max(v, 0) + slope min(v, 0) is leaky_relu's v > 0 ? v : slope v.
void addShiftActivate(float* __restrict y, const float* __restrict t, int64_t n, bool activation, float slope) {
  if (activation) {
#pragma omp simd
    for (int64_t i = 0; i < n; ++i) {
      const float v = y[i] + t[i];
      y[i] = std::max(v, 0.0f) + slope * std::min(v, 0.0f);
    }
  } else {
#pragma omp simd
    for (int64_t i = 0; i < n; ++i) y[i] += t[i];
  }
}

// A folded unary layer at inference, act(x W^T + shift), in blocks of rows on each thread:
// oneDNN's sgemm on the block, then the shift and the activation while it is still in cache.
// addmm went to OpenBLAS, which packs these skinny operands ([rows, 4..192] x [.., 4..128]) before
// multiplying, then made two more passes over the output (shift, activation): 15% of an inference.
// float on the CPU without gradients; anything else takes addmm.
torch::Tensor foldedUnary(const torch::Tensor& x, const torch::Tensor& weight, const torch::Tensor& shift,
                          bool activation, double slope) {
  const bool fused = x.is_cpu() && x.dim() == 2 && x.scalar_type() == torch::kFloat &&
                     weight.scalar_type() == torch::kFloat && shift.scalar_type() == torch::kFloat &&
                     !(torch::GradMode::is_enabled() && (x.requires_grad() || weight.requires_grad()));
  if (!fused) {
    auto y = torch::addmm(shift, x, weight.t());
    return activation ? torch::leaky_relu_(y, slope) : y;
  }
  const auto xc = x.contiguous(), wc = weight.contiguous(), sc = shift.contiguous();
  const int64_t m = xc.size(0), in = xc.size(1), out = wc.size(0);
  auto y = torch::empty({m, out}, xc.options());
  if (m == 0) return y;
  const float* xp = xc.data_ptr<float>();
  const float* wp = wc.data_ptr<float>();
  const float* sp = sc.data_ptr<float>();
  float* yp = y.data_ptr<float>();
  const auto a = static_cast<float>(slope);
  const int64_t rows = std::clamp<int64_t>((int64_t{256} << 10) / (4 * std::max(in, out)), 64, 4096);  // ~256 KB
  // The shift repeated for a block's rows, so that the epilogue is one flat loop (rows of 4-32
  // channels are too short to vectorise one by one).
  std::vector<float> tile(static_cast<std::size_t>(std::min(rows, m) * out));
  for (auto r = tile.begin(); r != tile.end(); r += out) std::copy(sp, sp + out, r);
  at::parallel_for(0, m, 64, [&](int64_t b0, int64_t b1) {
    for (int64_t begin = b0; begin < b1; begin += rows) {
      const int64_t end = std::min(b1, begin + rows);
      float* block = yp + begin * out;
      detail::blockGemm(false, true, end - begin, out, in, xp + begin * in, in, wp, in, 0.0f, block, out);
      addShiftActivate(block, tile.data(), (end - begin) * out, activation, a);
    }
  });
  return y;
}

}  // namespace

torch::Tensor linear(torch::nn::Linear& layer, const torch::Tensor& x) {
  if (!layer->bias.defined() || x.dim() != 2) return layer->forward(x);
  return foldedUnary(x, layer->weight, layer->bias, false, 0.0);
}

ChannelAffine batchNormAffine(const torch::nn::BatchNorm1d& bn) {
  torch::NoGradGuard no_grad;
  const auto& o = bn->options;
  const auto scale = o.affine() ? bn->weight / torch::sqrt(bn->running_var + o.eps())
                                : 1.0 / torch::sqrt(bn->running_var + o.eps());
  const auto shift = (o.affine() ? bn->bias : torch::zeros_like(scale)) - bn->running_mean * scale;
  return {scale.clone(), shift.clone()};
}

UnaryBlockImpl::UnaryBlockImpl(int in, int out, const BlockOptions& options, bool activation)
    : slope_(options.leaky_slope), activation_(activation) {
  linear_ = register_module("linear", torch::nn::Linear(torch::nn::LinearOptions(in, out).bias(false)));
  bn_ = register_module("bn", batchNorm(out, options));
}

torch::Tensor UnaryBlockImpl::forward(const torch::Tensor& x) {
  if (shift_.defined()) return foldedUnary(x, linear_->weight, shift_, activation_, slope_);  // folded: one pass
  auto y = bn_(linear_(x));
  return activation_ ? torch::leaky_relu(y, slope_) : y;
}

void UnaryBlockImpl::foldBatchNorm() {
  if (shift_.defined()) return;
  const ChannelAffine a = batchNormAffine(bn_);
  torch::NoGradGuard no_grad;
  linear_->weight.mul_(a.scale.unsqueeze(1));  // [out, in]: row c scaled
  shift_ = a.shift;
}

KPConvLayerImpl::KPConvLayerImpl(int in, int out, int kernel_points, double radius, double extent)
    : extent_(extent) {
  weights_ = register_parameter("weights", torch::empty({kernel_points, in, out}));
  // KPConv's initialisation: Kaiming uniform as for a Linear layer of fan-in `in`.
  const double bound = 1.0 / std::sqrt(static_cast<double>(in));
  torch::NoGradGuard no_grad;
  weights_.uniform_(-bound, bound);
  const auto kp = rigidKernelPoints(kernel_points, static_cast<float>(kKernelSphere * radius));
  auto t = torch::empty({kernel_points, 3});
  for (int k = 0; k < kernel_points; ++k)
    for (int d = 0; d < 3; ++d) t[k][d] = kp[static_cast<std::size_t>(k)][d];
  kernel_points_ = register_buffer("kernel_points", t);
}

torch::Tensor KPConvLayerImpl::forward(const torch::Tensor& query, const torch::Tensor& support,
                                       const torch::Tensor& neighbors, const torch::Tensor& features) {
  return kpconv(query, support, neighbors, features, kernel_points_, weights_, extent_);
}

void KPConvLayerImpl::scaleOutputs(const torch::Tensor& scale) {
  torch::NoGradGuard no_grad;
  weights_.mul_(scale.view({1, 1, -1}));  // [K, in, out]
}

SimpleBlockImpl::SimpleBlockImpl(int in, int out, int kernel_points, double radius, double extent,
                                 const BlockOptions& options)
    : slope_(options.leaky_slope) {
  conv_ = register_module("conv", KPConvLayer(in, out, kernel_points, radius, extent));
  bn_ = register_module("bn", batchNorm(out, options));
}

torch::Tensor SimpleBlockImpl::forward(const BlockGeometry& g, const torch::Tensor& x) {
  if (shift_.defined()) return torch::leaky_relu_(conv_(g.query, g.support, g.neighbors, x).add_(shift_), slope_);
  return torch::leaky_relu(bn_(conv_(g.query, g.support, g.neighbors, x)), slope_);
}

void SimpleBlockImpl::foldBatchNorm() {
  if (shift_.defined()) return;
  const ChannelAffine a = batchNormAffine(bn_);
  conv_->scaleOutputs(a.scale);
  shift_ = a.shift;
}

ResnetBottleneckImpl::ResnetBottleneckImpl(int in, int out, bool strided, int kernel_points, double radius,
                                           double extent, const BlockOptions& options)
    : strided_(strided), slope_(options.leaky_slope) {
  const int mid = out / 4;
  reduce_ = register_module("reduce", UnaryBlock(in, mid, options));
  conv_ = register_module("conv", KPConvLayer(mid, mid, kernel_points, radius, extent));
  bn_ = register_module("bn", batchNorm(mid, options));
  expand_ = register_module("expand", UnaryBlock(mid, out, options, false));
  if (in != out) shortcut_ = register_module("shortcut", UnaryBlock(in, out, options, false));
}

torch::Tensor ResnetBottleneckImpl::forward(const BlockGeometry& g, const torch::Tensor& x) {
  auto y = reduce_(x);
  if (shift_.defined()) {
    y = torch::leaky_relu_(conv_(g.query, g.support, g.neighbors, y).add_(shift_), slope_);
  } else {
    y = torch::leaky_relu(bn_(conv_(g.query, g.support, g.neighbors, y)), slope_);
  }
  y = expand_(y);
  auto s = strided_ ? maxPool(x, g.neighbors) : x;
  if (shortcut_) s = shortcut_(s);
  // y is this block's own tensor: the sum and the activation may overwrite it.
  return shift_.defined() ? torch::leaky_relu_(y.add_(s), slope_) : torch::leaky_relu(y + s, slope_);
}

void ResnetBottleneckImpl::foldBatchNorm() {
  if (shift_.defined()) return;
  reduce_->foldBatchNorm();
  const ChannelAffine a = batchNormAffine(bn_);
  conv_->scaleOutputs(a.scale);
  shift_ = a.shift;
  expand_->foldBatchNorm();
  if (shortcut_) shortcut_->foldBatchNorm();
}

torch::Tensor maxPool(const torch::Tensor& x, const torch::Tensor& neighbors) {
  if (!torch::GradMode::is_enabled() && x.device().is_cpu() && x.scalar_type() == torch::kFloat && x.dim() == 2 &&
      neighbors.scalar_type() == torch::kLong && neighbors.dim() == 2 && neighbors.size(1) > 0) {
    return gatherMax(x, neighbors);
  }
  const auto gathered =
      withShadowRow(x).index_select(0, neighbors.reshape({-1})).reshape({neighbors.size(0), neighbors.size(1), x.size(1)});
  // Without gradients the values alone: max(dim) also finds every argmax, which only its
  // backward reads (3x the time of amax on the pools of a real volume).
  if (!torch::GradMode::is_enabled()) return gathered.amax(1);
  return std::get<0>(gathered.max(1));
}

torch::Tensor nearestUpsample(const torch::Tensor& x, const torch::Tensor& upsample) {
  const auto idx = upsample.dim() == 2 ? upsample.select(1, 0) : upsample;
  // The pyramid's upsampling indices name a point each (padding only in hand-made ones): then
  // no shadow row, which was a copy of x per level.
  if (idx.numel() > 0 && idx.max().item<int64_t>() < x.size(0)) return x.index_select(0, idx);
  return withShadowRow(x).index_select(0, idx);
}

}  // namespace pls4d::model
