#include "pls4d/model/inference.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <tuple>

#include "pls4d/core/error.hpp"
#include "pls4d/core/label_config.hpp"
#include "pls4d/model/checkpoint.hpp"
#include "pls4d/model/runtime.hpp"

namespace pls4d::model {

struct PanopticNetwork::Impl {
  InferenceOptions options;
  torch::Device device{torch::kCPU};
  PanopticNet net{nullptr};
};

namespace {

// [n0, in_features]: each input column, averaged over the points of each level-0 voxel.
torch::Tensor level0Features(const Architecture& arch, const NetworkInput& input, const std::vector<int64_t>& to0,
                             std::size_t n0) {
  const std::size_t n = input.size();
  const auto cols = static_cast<std::size_t>(arch.in_features);
  std::vector<float> sum(n0 * cols, 0.0f), count(n0, 0.0f);
  for (std::size_t i = 0; i < n; ++i) {
    const auto j = static_cast<std::size_t>(to0[i]);
    count[j] += 1.0f;
    float* row = &sum[j * cols];
    for (std::size_t c = 0; c < cols; ++c) {
      switch (arch.inputs[c]) {
        case InputFeature::kOne: row[c] += 1.0f; break;
        case InputFeature::kSensorZ: row[c] += input.sensor_z[i]; break;
        case InputFeature::kRemission: row[c] += input.remission[i]; break;
        case InputFeature::kTime: row[c] += input.xyzt[4 * i + 3]; break;
      }
    }
  }
  auto features = torch::empty({static_cast<int64_t>(n0), static_cast<int64_t>(cols)});
  float* f = features.data_ptr<float>();
  for (std::size_t j = 0; j < n0; ++j) {
    for (std::size_t c = 0; c < cols; ++c) {
      // A voxel without members (none here: level 0 is built from these points) keeps [1, 0...].
      f[j * cols + c] = count[j] > 0 ? sum[j * cols + c] / count[j] : (arch.inputs[c] == InputFeature::kOne ? 1.0f : 0.0f);
    }
  }
  return features;
}

PyramidOptions inferencePyramid(const Architecture& arch, const InferenceOptions& options) {
  auto o = pyramidOptions(arch, options.subsample_input, options.threads);
  o.upsample = options.upsample_to_parent ? Upsample::kParent : Upsample::kNearest;
  return o;
}

// The decoder's shared feature of one pass over the pyramid of the volume's points.
torch::Tensor decoderFeature(PanopticNet& net, const torch::Device& device, const PointPyramid& pyramid,
                             const NetworkInput& input) {
  // Level-0 features are voxel means of the members' inputs, as the volume's barycentres are.
  const auto features = level0Features(net->architecture(), input, pyramid.input_to_level0, pyramid.levels[0].size());
  return net->decoderFeature(toTensors(pyramid).to(device), features.to(device));
}

// Test-time augmentation: the network again on the volume mirrored in y, in x, then in both
// (options.test_time_flips of them), its class probabilities and objectness averaged with the
// first pass's (`logits`, `objectness`; `index`: each point's level-0 voxel of the first pass).
// Training flipped its crops, so the mirrored scene is one the network knows; its kernel points
// are not symmetric, so it sees it differently.
void addMirroredPasses(PanopticNet& net, const InferenceOptions& options, const torch::Device& device,
                       const std::vector<Eigen::Vector3f>& points, const NetworkInput& input,
                       const torch::Tensor& index, std::size_t n0, torch::Tensor& logits, torch::Tensor& objectness) {
  const auto& arch = net->architecture();
  // Each member point carries its voxel's class probabilities and objectness of a mirrored pass
  // back to its voxel of the first pass, averaged over the members: the voxels of the two
  // passes are nearly the same (the centre is on every level's grid, so a mirrored border is a
  // border), but not exactly, and each point is counted once.
  const auto n0_long = static_cast<int64_t>(n0);
  const auto members =
      torch::zeros({n0_long}, logits.options()).index_add_(0, index, torch::ones({index.size(0)}, logits.options()));
  torch::Tensor probability = torch::softmax(logits, 1);
  const std::array<std::array<float, 2>, 3> signs{{{1.0f, -1.0f}, {-1.0f, 1.0f}, {-1.0f, -1.0f}}};
  std::vector<Eigen::Vector3f> mirrored(points.size());
  for (int k = 0; k < options.test_time_flips; ++k) {
    const auto& [sx, sy] = signs[static_cast<std::size_t>(k)];
    for (std::size_t i = 0; i < points.size(); ++i) mirrored[i] = {sx * points[i].x(), sy * points[i].y(), points[i].z()};
    const auto pyramid = buildPointPyramid(mirrored, inferencePyramid(arch, options));
    const auto& to0 = pyramid.input_to_level0;
    const auto f = decoderFeature(net, device, pyramid, input);
    const auto own = torch::from_blob(const_cast<int64_t*>(to0.data()), {static_cast<int64_t>(to0.size())}, torch::kLong)
                         .to(device);
    const auto p = torch::softmax(net->semanticLogits(f), 1).index_select(0, own);
    probability += torch::zeros_like(probability).index_add_(0, index, p) / members.unsqueeze(1);
    objectness =
        objectness + torch::zeros_like(objectness).index_add_(0, index, net->objectness(f).index_select(0, own)) / members;
  }
  const auto passes = static_cast<double>(options.test_time_flips + 1);
  objectness = objectness / passes;
  // As logits, so that the class prior and the probability below read the mean as they read one pass.
  logits = torch::log((probability / passes).clamp_min(1e-12));
}

torch::Device parseDevice(const std::string& name) {
  if (name == "cpu") return torch::Device(torch::kCPU);
  if (name == "cuda" || name.rfind("cuda:", 0) == 0) {
    if (!torch::cuda::is_available()) {
      throw Error(ErrorCode::kInvalidArgument, "device",
                  "'" + name + "' requested but CUDA is not available (this LibTorch build or machine has no CUDA device); use 'cpu'");
    }
    try {
      return torch::Device(name);
    } catch (const c10::Error&) {
      throw Error(ErrorCode::kInvalidArgument, "device", "'" + name + "' is not a valid CUDA device");
    }
  }
  throw Error(ErrorCode::kInvalidArgument, "device", "unknown device '" + name + "' (cpu, cuda, cuda:N)");
}

}  // namespace

PanopticNetwork::PanopticNetwork(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
PanopticNetwork::PanopticNetwork(PanopticNetwork&&) noexcept = default;
PanopticNetwork& PanopticNetwork::operator=(PanopticNetwork&&) noexcept = default;
PanopticNetwork::~PanopticNetwork() = default;

PanopticNetwork PanopticNetwork::load(const std::string& checkpoint, const InferenceOptions& options) {
  if (options.threads < 1) throw Error(ErrorCode::kInvalidArgument, "threads", "must be >= 1");
  if (options.test_time_flips < 0 || options.test_time_flips > 3)
    throw Error(ErrorCode::kInvalidArgument, "test_time_flips", "must be 0-3, not " + std::to_string(options.test_time_flips));
  auto impl = std::make_unique<Impl>();
  impl->options = options;
  impl->device = parseDevice(options.device);
  configureRuntime(options.threads);
  impl->net = loadCheckpoint(checkpoint);
  const auto classes = static_cast<std::size_t>(impl->net->architecture().num_classes);
  if (!options.class_logit_bias.empty() && options.class_logit_bias.size() != classes) {
    throw Error(ErrorCode::kMismatch, "class_logit_bias",
                std::to_string(options.class_logit_bias.size()) + " values, but " + checkpoint + " predicts " +
                    std::to_string(classes) + " classes");
  }
  if (!options.class_logit_bias.empty() && options.bias_keeps_kind && classes <= LabelConfig::kLastThing) {
    throw Error(ErrorCode::kMismatch, "class_logit_bias",
                checkpoint + " predicts " + std::to_string(classes) + " classes, no stuff class besides the 8 things");
  }
  for (const float b : options.class_logit_bias) {
    if (!std::isfinite(b)) throw Error(ErrorCode::kInvalidArgument, "class_logit_bias", "values must be finite");
  }
  impl->net->eval();
  impl->net->foldBatchNorm();  // inference only: two memory passes fewer per block
  impl->net->to(impl->device);
  return PanopticNetwork(std::move(impl));
}

const Architecture& PanopticNetwork::architecture() const { return impl_->net->architecture(); }
const InferenceOptions& PanopticNetwork::options() const { return impl_->options; }

void PanopticNetwork::warmUp(std::size_t points) const {
  NetworkInput in;
  in.xyzt.reserve(4 * points);
  in.sensor_z.reserve(points);
  // Rings of ground out to 50 m and, every eighth point, a wall 30 m away: a real scan's mix of
  // dense and sparse voxels, so that every level of the pyramid is populated.
  for (std::size_t i = 0; i < points; ++i) {
    const double a = 2.399963 * static_cast<double>(i);  // golden angle
    const bool wall = i % 8 == 0;
    const double r = wall ? 30.0 : 3.0 + 47.0 * std::sqrt(static_cast<double>(i) / static_cast<double>(points));
    const double z = wall ? -1.7 + 4.0 * static_cast<double>(i % 64) / 64.0 : -1.7;
    in.xyzt.insert(in.xyzt.end(), {static_cast<float>(r * std::cos(a)), static_cast<float>(r * std::sin(a)),
                                   static_cast<float>(z), static_cast<float>(i % 4)});
    in.sensor_z.push_back(static_cast<float>(z));
    in.remission.push_back(wall ? 0.25f : 0.3f);
  }
  infer(in);
}

NetworkOutput PanopticNetwork::infer(const NetworkInput& input) const {
  const std::size_t n = input.size();
  if (n == 0) throw Error(ErrorCode::kInvalidArgument, "NetworkInput", "empty volume");
  const bool remission = architecture().reads(InputFeature::kRemission);
  if (remission && input.remission.size() != n) {
    throw Error(ErrorCode::kInvalidArgument, "NetworkInput.remission",
                std::to_string(input.remission.size()) + " values for " + std::to_string(n) +
                    " points: this model reads the sensor's remission");
  }
  if (input.xyzt.size() != 4 * n) {
    throw Error(ErrorCode::kInvalidArgument, "NetworkInput.xyzt",
                std::to_string(input.xyzt.size()) + " values for " + std::to_string(n) + " points (need 4 per point)");
  }
  for (std::size_t i = 0; i < n; ++i) {
    for (int d = 0; d < 3; ++d) {
      if (!std::isfinite(input.xyzt[4 * i + static_cast<std::size_t>(d)]) || !std::isfinite(input.sensor_z[i])) {
        throw Error(ErrorCode::kInvalidArgument, "NetworkInput", "non-finite value at point " + std::to_string(i));
      }
    }
    if (remission && !std::isfinite(input.remission[i]))
      throw Error(ErrorCode::kInvalidArgument, "NetworkInput.remission", "non-finite value at point " + std::to_string(i));
  }
  const auto& arch = architecture();
  // Centred, so that float coordinates keep millimetres far from the origin, on the per-axis
  // median snapped to a multiple of the coarsest grid: every level's voxels are then those of
  // the uncentred volume, and one far point cannot move them. (The mean moved every voxel
  // border by 4 mm for one point 500 m out, which changed 4% of a real scan's labels.)
  const double snap = arch.first_grid * std::ldexp(1.0, arch.numLevels() - 1);
  double c[3];
  {
    std::vector<float> axis(n);
    for (int d = 0; d < 3; ++d) {
      for (std::size_t i = 0; i < n; ++i) axis[i] = input.xyzt[4 * i + static_cast<std::size_t>(d)];
      std::nth_element(axis.begin(), axis.begin() + static_cast<std::ptrdiff_t>(n / 2), axis.end());
      c[d] = std::round(static_cast<double>(axis[n / 2]) / snap) * snap;
    }
  }
  std::vector<Eigen::Vector3f> points(n);
  for (std::size_t i = 0; i < n; ++i)
    for (int d = 0; d < 3; ++d) points[i][d] = static_cast<float>(input.xyzt[4 * i + static_cast<std::size_t>(d)] - c[d]);
  const auto pyramid = buildPointPyramid(points, inferencePyramid(arch, impl_->options));
  const auto& to0 = pyramid.input_to_level0;
  const std::size_t n0 = pyramid.levels[0].size();
  torch::InferenceMode guard;
  auto& net = impl_->net;
  const auto f = decoderFeature(net, impl_->device, pyramid, input);
  auto logits = net->semanticLogits(f);
  const auto index = torch::from_blob(const_cast<int64_t*>(to0.data()), {static_cast<int64_t>(n)}, torch::kLong)
                         .to(impl_->device);
  torch::Tensor objectness = net->objectness(f);
  if (impl_->options.test_time_flips > 0) {
    addMirroredPasses(net, impl_->options, impl_->device, points, input, index, n0, logits, objectness);
  }
  const int64_t things = LabelConfig::kLastThing;  // learning classes 1..8 are logits 0..7
  torch::Tensor prob, cls;
  const auto& bias = impl_->options.class_logit_bias;
  if (bias.empty()) {
    std::tie(prob, cls) = torch::softmax(logits, 1).max(1);
  } else {
    const auto adjusted =
        logits +
        torch::from_blob(const_cast<float*>(bias.data()), {1, static_cast<int64_t>(bias.size())}, torch::kFloat).to(impl_->device);
    if (impl_->options.bias_keeps_kind) {
      // Thing or stuff as the network says (the instances come from that), the class within it biased.
      const auto thing_best = adjusted.slice(1, 0, things).argmax(1);
      const auto stuff_best = adjusted.slice(1, things).argmax(1) + things;
      cls = torch::where(logits.argmax(1) < things, thing_best, stuff_best);
    } else {
      cls = adjusted.argmax(1);
    }
    prob = torch::softmax(adjusted, 1).gather(1, cls.unsqueeze(1)).squeeze(1);
  }
  // Objectness everywhere: the importance sampling of past scans weighs every point by it, and
  // where the semantic head errs it still marks the things (with 0 for stuff, LSTQ on the unseen
  // 01, 02, 09, 10 fell from 24.0 to 22.5). Embedding and variance on the voxels whose class is
  // a thing (or on all of them), one row per such voxel, named by each point's `row` (spread to
  // every point they were 20 floats x 160k points, 13 MB written per volume for the clustering
  // to read back the thing points' rows alone).
  std::vector<std::uint32_t> voxel_row(n0);
  torch::Tensor embedding, variance;
  if (impl_->options.embedding_heads_on_things) {
    const auto thing_voxels = (cls < things).nonzero().squeeze(1);
    if (thing_voxels.numel() > 0) {
      const auto ft = f.index_select(0, thing_voxels);
      embedding = net->embedding(ft);
      variance = net->variance(ft);
    } else {
      embedding = torch::empty({0, arch.embedding_dim}, f.options());
      variance = torch::empty({0, arch.embedding_dim + 4}, f.options());
    }
    std::fill(voxel_row.begin(), voxel_row.end(), NetworkOutput::kNoRow);
    const auto tv = thing_voxels.cpu().contiguous();
    const int64_t* t = tv.data_ptr<int64_t>();
    for (int64_t k = 0; k < tv.numel(); ++k) voxel_row[static_cast<std::size_t>(t[k])] = static_cast<std::uint32_t>(k);
  } else {
    embedding = net->embedding(f);
    variance = net->variance(f);
    for (std::size_t v = 0; v < n0; ++v) voxel_row[v] = static_cast<std::uint32_t>(v);
  }
  const auto cls_n = (cls.index_select(0, index) + 1).to(torch::kUInt8).cpu().contiguous();
  const auto prob_n = prob.index_select(0, index).cpu().contiguous();
  const auto obj_n = objectness.index_select(0, index).cpu().contiguous();
  const auto emb_n = embedding.cpu().contiguous();
  const auto var_n = variance.cpu().contiguous();

  NetworkOutput r;
  r.embedding_dim = arch.embedding_dim;
  r.semantic.assign(cls_n.data_ptr<std::uint8_t>(), cls_n.data_ptr<std::uint8_t>() + n);
  r.semantic_probability.assign(prob_n.data_ptr<float>(), prob_n.data_ptr<float>() + n);
  r.objectness.assign(obj_n.data_ptr<float>(), obj_n.data_ptr<float>() + n);
  r.embedding.assign(emb_n.data_ptr<float>(), emb_n.data_ptr<float>() + emb_n.numel());
  r.variance.assign(var_n.data_ptr<float>(), var_n.data_ptr<float>() + var_n.numel());
  r.row.resize(n);
  for (std::size_t i = 0; i < n; ++i) r.row[i] = voxel_row[static_cast<std::size_t>(to0[i])];
  return r;
}

}  // namespace pls4d::model
