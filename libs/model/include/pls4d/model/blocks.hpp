#pragma once
// The KPFCNN blocks (paper Sec. 3.1; KPConv, Thomas et al. 2019): unary, simple, resnetb,
// resnetb_strided and nearest upsampling. Model code only: includes torch.
#include <torch/torch.h>

namespace pls4d::model {

// Per-block settings shared by the whole network.
struct BlockOptions {
  double bn_momentum = 0.02;
  double leaky_slope = 0.1;
};

// Inference only: a block's BatchNorm, in eval mode the per-channel affine map x * scale + shift
// of its running statistics, folded into the weights before it (scale) and one in-place add
// (shift). The block then skips the BatchNorm and its activation runs in place: two memory
// passes and two allocations fewer per block. A folded block must not be trained or saved
// (PanopticNetImpl::foldBatchNorm, saveCheckpoint refuses it).
struct ChannelAffine {
  torch::Tensor scale, shift;  // [channels]
};
ChannelAffine batchNormAffine(const torch::nn::BatchNorm1d& bn);

// Linear (no bias) + BatchNorm + LeakyReLU (the activation optional).
class UnaryBlockImpl : public torch::nn::Module {
 public:
  UnaryBlockImpl(int in, int out, const BlockOptions& options, bool activation = true);
  torch::Tensor forward(const torch::Tensor& x);
  void foldBatchNorm();

 private:
  torch::nn::Linear linear_{nullptr};
  torch::nn::BatchNorm1d bn_{nullptr};
  torch::Tensor shift_;  // defined once folded
  double slope_;
  bool activation_;
};
TORCH_MODULE(UnaryBlock);

// One rigid KPConv layer: weights [K, in, out] and fixed kernel points (a buffer).
class KPConvLayerImpl : public torch::nn::Module {
 public:
  KPConvLayerImpl(int in, int out, int kernel_points, double radius, double extent);
  torch::Tensor forward(const torch::Tensor& query, const torch::Tensor& support, const torch::Tensor& neighbors,
                        const torch::Tensor& features);
  // Multiplies output channel c of the weights by scale[c] (folding a BatchNorm).
  void scaleOutputs(const torch::Tensor& scale);

 private:
  torch::Tensor weights_;
  torch::Tensor kernel_points_;
  double extent_;
};
TORCH_MODULE(KPConvLayer);

// The geometry a block runs on: query points, support points and for each query its H
// neighbours among the support (index = number of support points for "none").
struct BlockGeometry {
  torch::Tensor query;      // [M, 3]
  torch::Tensor support;    // [N, 3]
  torch::Tensor neighbors;  // [M, H] int64
};

// simple: KPConv in -> out, BN, LeakyReLU.
class SimpleBlockImpl : public torch::nn::Module {
 public:
  SimpleBlockImpl(int in, int out, int kernel_points, double radius, double extent, const BlockOptions& options);
  torch::Tensor forward(const BlockGeometry& g, const torch::Tensor& x);
  void foldBatchNorm();

 private:
  KPConvLayer conv_{nullptr};
  torch::nn::BatchNorm1d bn_{nullptr};
  torch::Tensor shift_;  // defined once folded
  double slope_;
};
TORCH_MODULE(SimpleBlock);

// resnetb: unary in -> out/4, KPConv, BN, LeakyReLU, unary out/4 -> out, plus a shortcut
// (unary when the width changes, max-pooled over the neighbours when strided), LeakyReLU.
class ResnetBottleneckImpl : public torch::nn::Module {
 public:
  ResnetBottleneckImpl(int in, int out, bool strided, int kernel_points, double radius, double extent,
                       const BlockOptions& options);
  torch::Tensor forward(const BlockGeometry& g, const torch::Tensor& x);
  void foldBatchNorm();

 private:
  UnaryBlock reduce_{nullptr};
  KPConvLayer conv_{nullptr};
  torch::nn::BatchNorm1d bn_{nullptr};
  torch::Tensor shift_;  // of bn_, defined once folded
  UnaryBlock expand_{nullptr};
  UnaryBlock shortcut_{nullptr};  // null when in == out
  bool strided_;
  double slope_;
};
TORCH_MODULE(ResnetBottleneck);

// Max of x over each query's neighbours (missing neighbours read a zero row).
torch::Tensor maxPool(const torch::Tensor& x, const torch::Tensor& neighbors);
// x of the coarse level read at each fine point's nearest coarse point: upsample [M] or [M, 1].
torch::Tensor nearestUpsample(const torch::Tensor& x, const torch::Tensor& upsample);
// layer->forward(x); at inference (no gradient) on the CPU, in the folded unary layers' one pass.
torch::Tensor linear(torch::nn::Linear& layer, const torch::Tensor& x);

}  // namespace pls4d::model
