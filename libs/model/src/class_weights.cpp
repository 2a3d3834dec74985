#include "pls4d/model/class_weights.hpp"

#include <algorithm>
#include <cmath>

#include "pls4d/core/error.hpp"

namespace pls4d::model {

ClassWeighting parseClassWeighting(const std::string& text, const std::string& where) {
  if (text == "none") return ClassWeighting::kNone;
  if (text == "inverse_sqrt_frequency") return ClassWeighting::kInverseSqrtFrequency;
  throw Error(ErrorCode::kConfig, where, "'" + text + "' is not one of: none, inverse_sqrt_frequency");
}

const char* toString(ClassWeighting weighting) {
  return weighting == ClassWeighting::kNone ? "none" : "inverse_sqrt_frequency";
}

std::vector<double> classWeights(const std::vector<std::uint64_t>& counts, ClassWeighting weighting,
                                 double max_weight) {
  if (weighting == ClassWeighting::kNone || counts.empty()) return {};
  std::vector<double> w(counts.size(), 1.0);
  w[0] = 0.0;
  double total = 0.0, weighted = 0.0;
  for (std::size_t c = 1; c < counts.size(); ++c) {
    if (counts[c] == 0) continue;
    const auto n = static_cast<double>(counts[c]);
    w[c] = 1.0 / std::sqrt(n);
    total += n;
    weighted += n * w[c];
  }
  if (total == 0.0) return std::vector<double>(counts.size(), 1.0);
  // Mean weight per labelled point = 1 (sum_c n_c w_c / sum_c n_c): torch's weighted mean divides
  // by the weights anyway, so this only fixes what max_weight means (relative to that mean).
  const double scale = total / weighted;
  for (std::size_t c = 1; c < counts.size(); ++c)
    if (counts[c] > 0) w[c] = std::min(max_weight, w[c] * scale);
  return w;
}

}  // namespace pls4d::model
