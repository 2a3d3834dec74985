#include "pls4d/volume/objectness_target.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>

#include <Eigen/Core>

#include "pls4d/core/error.hpp"
#include "pls4d/core/ids.hpp"

namespace pls4d::volume {
namespace {

struct Box {
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(std::numeric_limits<float>::max());
  Eigen::Vector3f hi = Eigen::Vector3f::Constant(std::numeric_limits<float>::lowest());
  float gmin = std::numeric_limits<float>::max();
  float gmax = std::numeric_limits<float>::lowest();
};

void checkSizes(const PointCloud& points, const std::vector<std::uint32_t>& labels) {
  if (labels.size() != points.size()) {
    throw Error(ErrorCode::kMismatch, "groundTruthObjectness",
                std::to_string(labels.size()) + " labels for " + std::to_string(points.size()) + " points");
  }
}

}  // namespace

std::vector<float> groundTruthObjectness(const PointCloud& points, const std::vector<std::uint32_t>& labels,
                                         const LabelConfig& config, float sigma) {
  checkSizes(points, labels);
  if (!(sigma > 0.0f)) throw Error(ErrorCode::kInvalidArgument, "groundTruthObjectness", "sigma must be > 0");
  const auto& lut = config.learningLut();
  auto isInstance = [&](std::uint32_t label) {
    return instanceOf(label) != 0 && config.isThing(lut[semanticOf(label)]);
  };
  // The full 32-bit label is the (semantic, instance) pair that names an object.
  std::unordered_map<std::uint32_t, Box> boxes;
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (!isInstance(labels[i])) continue;
    Box& b = boxes[labels[i]];
    b.lo = b.lo.cwiseMin(points.xyz(i));
    b.hi = b.hi.cwiseMax(points.xyz(i));
  }
  std::vector<float> g(labels.size(), 0.0f);
  const float inv2s2 = 1.0f / (2.0f * sigma * sigma);
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (!isInstance(labels[i])) continue;
    Box& b = boxes[labels[i]];
    const Eigen::Vector3f centre = 0.5f * (b.lo + b.hi);
    g[i] = std::exp(-(points.xyz(i) - centre).squaredNorm() * inv2s2);
    b.gmin = std::min(b.gmin, g[i]);
    b.gmax = std::max(b.gmax, g[i]);
  }
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (!isInstance(labels[i])) continue;
    const Box& b = boxes[labels[i]];
    const float range = b.gmax - b.gmin;
    g[i] = range > 0.0f ? (g[i] - b.gmin) / range : 1.0f;
  }
  return g;
}

ScanPredictions groundTruthPredictions(const PointCloud& points, const std::vector<std::uint32_t>& labels,
                                       const LabelConfig& config, float sigma) {
  ScanPredictions out;
  out.objectness = groundTruthObjectness(points, labels, config, sigma);
  out.learning_class.resize(labels.size());
  const auto& lut = config.learningLut();
  for (std::size_t i = 0; i < labels.size(); ++i) {
    const std::uint8_t c = lut[semanticOf(labels[i])];
    out.learning_class[i] = c == LabelConfig::kUnknown ? 0 : c;
  }
  return out;
}

}  // namespace pls4d::volume
