#pragma once
// The panoptic KPFCNN of the paper (Sec. 3.1): KPConv encoder-decoder built from an
// Architecture, and the four heads on its shared decoder feature. Model code only: includes
// torch (the torch-free entry point is inference.hpp).
#include <vector>

#include <torch/torch.h>

#include "pls4d/model/architecture.hpp"
#include "pls4d/model/blocks.hpp"
#include "pls4d/model/network_tensors.hpp"
#include "pls4d/model/point_pyramid.hpp"

namespace pls4d::model {

// A PointPyramid as tensors (views of nothing: copies, so the pyramid may go away).
struct PyramidTensors {
  std::vector<torch::Tensor> points;     // per level [N_l, 3] float
  std::vector<torch::Tensor> neighbors;  // per level [N_l, H_l] int64
  std::vector<torch::Tensor> pools;      // per level but the last [N_{l+1}, H_l] int64
  std::vector<torch::Tensor> upsamples;  // per level but the last [N_l] int64
  int numLevels() const { return static_cast<int>(points.size()); }
  PyramidTensors to(const torch::Device& device) const;
};
PyramidTensors toTensors(const PointPyramid& pyramid);

// The pyramid the architecture expects (grid, radius, neighbour caps from the YAML).
PyramidOptions pyramidOptions(const Architecture& a, bool subsample_input, int threads);

class PanopticNetImpl : public torch::nn::Module {
 public:
  explicit PanopticNetImpl(const Architecture& architecture);
  // features [N_0, in_features] for the points of level 0. Every head on every level-0 point.
  NetworkTensors forward(const PyramidTensors& pyramid, const torch::Tensor& features);
  // forward() in parts, for inference that runs the embedding heads on some points alone: the
  // shared decoder feature f [N_0, feature_dim], then each head on rows of it.
  torch::Tensor decoderFeature(const PyramidTensors& pyramid, const torch::Tensor& features);
  torch::Tensor semanticLogits(const torch::Tensor& f);  // [rows, num_classes]
  torch::Tensor objectness(const torch::Tensor& f);      // [rows], in (0, 1)
  torch::Tensor embedding(const torch::Tensor& f);       // [rows, D]
  torch::Tensor variance(const torch::Tensor& f);        // [rows, D + 4], > 0
  const Architecture& architecture() const { return architecture_; }
  // Width of the encoder at a level.
  int width(int level) const;
  // Inference only (after eval()): every BatchNorm folded into the weights before it (blocks.hpp,
  // ChannelAffine). The outputs stay those of the eval network up to float rounding; the
  // weights are no longer the trained ones, so a folded network cannot be trained or saved.
  void foldBatchNorm();
  bool folded() const { return folded_; }

 private:
  struct Head {
    UnaryBlock hidden{nullptr};
    torch::nn::Linear out{nullptr};
    torch::Tensor operator()(const torch::Tensor& f) { return linear(out, hidden->forward(f)); }
  };
  Head makeHead(const std::string& name, int outputs);

  Architecture architecture_;
  // Encoder block i is simple_[index_[i]] or resnet_[index_[i]] (by architecture_.encoder[i]).
  std::vector<SimpleBlock> simple_;
  std::vector<ResnetBottleneck> resnet_;
  std::vector<std::size_t> index_;
  std::vector<int> encoder_levels_;  // level each block reads
  std::vector<UnaryBlock> decoder_;            // decoder_[l]: into level l
  UnaryBlock project_{nullptr};                // only without strided blocks
  Head semantic_, objectness_, embedding_, variance_;
  bool folded_ = false;
};
TORCH_MODULE(PanopticNet);

}  // namespace pls4d::model
