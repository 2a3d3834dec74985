#include "pls4d/model/network.hpp"

#include "pls4d/core/error.hpp"

namespace pls4d::model {
namespace {

torch::Tensor indexTensor(const std::vector<int64_t>& v, int64_t rows) {
  auto t = torch::from_blob(const_cast<int64_t*>(v.data()), {static_cast<int64_t>(v.size())}, torch::kLong).clone();
  return rows > 0 ? t.reshape({rows, -1}) : t;
}

}  // namespace

PyramidTensors toTensors(const PointPyramid& pyramid) {
  PyramidTensors t;
  const auto& levels = pyramid.levels;
  for (std::size_t l = 0; l < levels.size(); ++l) {
    const auto& lv = levels[l];
    const auto n = static_cast<int64_t>(lv.size());
    // Eigen::Vector3f is three packed floats, so the point list is an [N, 3] float buffer.
    static_assert(sizeof(Eigen::Vector3f) == 3 * sizeof(float), "Vector3f must be packed");
    t.points.push_back(
        torch::from_blob(const_cast<float*>(lv.points.data()->data()), {n, 3}, torch::kFloat).clone());
    t.neighbors.push_back(indexTensor(lv.neighbors, n));
    if (l + 1 < levels.size()) {
      t.pools.push_back(indexTensor(lv.pools, static_cast<int64_t>(levels[l + 1].size())));
      t.upsamples.push_back(indexTensor(lv.upsamples, 0));
    }
  }
  return t;
}

PyramidTensors PyramidTensors::to(const torch::Device& device) const {
  PyramidTensors t;
  for (const auto& x : points) t.points.push_back(x.to(device));
  for (const auto& x : neighbors) t.neighbors.push_back(x.to(device));
  for (const auto& x : pools) t.pools.push_back(x.to(device));
  for (const auto& x : upsamples) t.upsamples.push_back(x.to(device));
  return t;
}

PyramidOptions pyramidOptions(const Architecture& a, bool subsample_input, int threads) {
  PyramidOptions o;
  o.first_grid = static_cast<float>(a.first_grid);
  o.conv_radius = static_cast<float>(a.conv_radius);
  o.max_neighbors = a.max_neighbors;
  o.subsample_input = subsample_input;
  o.threads = threads > 0 ? threads : 1;
  return o;
}

int PanopticNetImpl::width(int level) const { return architecture_.first_features << level; }

PanopticNetImpl::PanopticNetImpl(const Architecture& a) : architecture_(a) {
  const BlockOptions bo{a.bn_momentum, a.leaky_slope};
  int level = 0;
  int in = a.in_features;
  for (std::size_t i = 0; i < a.encoder.size(); ++i) {
    const auto name = "encoder" + std::to_string(i);
    const double r = a.radius(level);
    const double e = a.extent(level);
    encoder_levels_.push_back(level);
    if (a.encoder[i] == BlockKind::kSimple) {
      index_.push_back(simple_.size());
      simple_.push_back(register_module(name, SimpleBlock(in, width(level), a.kernel_points, r, e, bo)));
      in = width(level);
    } else {
      const bool strided = a.encoder[i] == BlockKind::kResnetbStrided;
      const int out = width(level + (strided ? 1 : 0));
      index_.push_back(resnet_.size());
      resnet_.push_back(register_module(name, ResnetBottleneck(in, out, strided, a.kernel_points, r, e, bo)));
      in = out;
      if (strided) ++level;
    }
  }
  // Decoder: into level l from level l + 1, concatenated with the encoder's level-l feature.
  for (int l = 0; l < a.numStrided(); ++l) {
    const int out = l == 0 ? a.feature_dim : width(l);
    decoder_.push_back(register_module("decoder" + std::to_string(l), UnaryBlock(width(l + 1) + width(l), out, bo)));
  }
  if (a.numStrided() == 0) project_ = register_module("project", UnaryBlock(width(0), a.feature_dim, bo));
  semantic_ = makeHead("semantic", a.num_classes);
  objectness_ = makeHead("objectness", 1);
  embedding_ = makeHead("embedding", a.embedding_dim);
  variance_ = makeHead("variance", a.embedding_dim + 4);
}

PanopticNetImpl::Head PanopticNetImpl::makeHead(const std::string& name, int outputs) {
  const BlockOptions bo{architecture_.bn_momentum, architecture_.leaky_slope};
  Head h;
  h.hidden = register_module(name + "_hidden", UnaryBlock(architecture_.feature_dim, architecture_.head_features, bo));
  h.out = register_module(name + "_out", torch::nn::Linear(architecture_.head_features, outputs));
  return h;
}

void PanopticNetImpl::foldBatchNorm() {
  if (is_training())
    throw Error(ErrorCode::kInvalidArgument, "PanopticNet::foldBatchNorm", "only an eval() network folds its BatchNorm");
  for (auto& b : simple_) b->foldBatchNorm();
  for (auto& b : resnet_) b->foldBatchNorm();
  for (auto& b : decoder_) b->foldBatchNorm();
  if (project_) project_->foldBatchNorm();
  for (Head* h : {&semantic_, &objectness_, &embedding_, &variance_}) h->hidden->foldBatchNorm();
  folded_ = true;
}

NetworkTensors PanopticNetImpl::forward(const PyramidTensors& p, const torch::Tensor& features) {
  const auto f = decoderFeature(p, features);
  NetworkTensors out;
  out.semantic_logits = semanticLogits(f);
  out.objectness = objectness(f);
  out.embedding = embedding(f);
  out.variance = variance(f);
  return out;
}

torch::Tensor PanopticNetImpl::semanticLogits(const torch::Tensor& f) { return semantic_(f); }
torch::Tensor PanopticNetImpl::objectness(const torch::Tensor& f) { return torch::sigmoid(objectness_(f)).squeeze(1); }
torch::Tensor PanopticNetImpl::embedding(const torch::Tensor& f) { return embedding_(f); }
torch::Tensor PanopticNetImpl::variance(const torch::Tensor& f) {
  return torch::relu(variance_(f)) + architecture_.variance_epsilon;
}

torch::Tensor PanopticNetImpl::decoderFeature(const PyramidTensors& p, const torch::Tensor& features) {
  const auto& a = architecture_;
  if (p.numLevels() != a.numLevels()) {
    throw Error(ErrorCode::kInvalidArgument, "PanopticNet::forward",
                "pyramid has " + std::to_string(p.numLevels()) + " levels, the architecture " +
                    std::to_string(a.numLevels()));
  }
  if (features.dim() != 2 || features.size(0) != p.points[0].size(0) || features.size(1) != a.in_features) {
    throw Error(ErrorCode::kInvalidArgument, "PanopticNet::forward",
                "features must be [N_0=" + std::to_string(p.points[0].size(0)) + ", " + std::to_string(a.in_features) + "]");
  }
  std::vector<torch::Tensor> skips;
  auto x = features;
  for (std::size_t i = 0; i < a.encoder.size(); ++i) {
    const auto l = static_cast<std::size_t>(encoder_levels_[i]);
    if (a.encoder[i] == BlockKind::kSimple) {
      x = simple_[index_[i]](BlockGeometry{p.points[l], p.points[l], p.neighbors[l]}, x);
    } else if (a.encoder[i] == BlockKind::kResnetbStrided) {
      skips.push_back(x);
      x = resnet_[index_[i]](BlockGeometry{p.points[l + 1], p.points[l], p.pools[l]}, x);
    } else {
      x = resnet_[index_[i]](BlockGeometry{p.points[l], p.points[l], p.neighbors[l]}, x);
    }
  }
  for (int l = a.numStrided() - 1; l >= 0; --l) {
    const auto u = static_cast<std::size_t>(l);
    x = decoder_[u](torch::cat({nearestUpsample(x, p.upsamples[u]), skips[u]}, 1));
  }
  if (project_) x = project_(x);
  return x;
}

}  // namespace pls4d::model
