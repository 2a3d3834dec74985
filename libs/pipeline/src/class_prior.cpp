#include "pls4d/pipeline/class_prior.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "pls4d/core/error.hpp"

namespace pls4d::pipeline {

std::vector<float> classPriorBias(const LabelConfig& labels, double strength) {
  if (!(strength >= 0.0) || !std::isfinite(strength)) {
    throw Error(ErrorCode::kConfig, "class_prior", "must be a finite number >= 0, got " + std::to_string(strength));
  }
  if (strength == 0.0) return {};
  const auto& shares = labels.learningShares();
  if (shares.empty()) {
    throw Error(ErrorCode::kConfig, labels.source() + ": content",
                "missing: class_prior " + std::to_string(strength) + " needs the point share of each class");
  }
  // A class with no points in `content` is held at a share of one in a million, not -inf.
  constexpr double kFloor = 1e-6;
  std::vector<float> bias;
  double mean = 0.0;
  for (std::size_t c = 1; c < shares.size(); ++c) {
    const double b = strength * std::log(std::max(shares[c], kFloor));
    bias.push_back(static_cast<float>(b));
    mean += b;
  }
  mean /= static_cast<double>(bias.size());
  for (auto& b : bias) b = static_cast<float>(b - mean);
  return bias;
}

}  // namespace pls4d::pipeline
