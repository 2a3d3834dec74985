#include "pls4d/metrics/semantic_confusion.hpp"

namespace pls4d::metrics {

SemanticConfusion::SemanticConfusion(int num_classes)
    : n_(num_classes), m_(static_cast<std::size_t>(num_classes * num_classes), 0) {}

void SemanticConfusion::add(const std::vector<LabelPair>& pairs) {
  for (const auto& p : pairs) m_[static_cast<std::size_t>(p.pred_class * n_ + p.gt_class)] += p.count;
}

void SemanticConfusion::merge(const SemanticConfusion& other) {
  for (std::size_t i = 0; i < m_.size(); ++i) m_[i] += other.m_[i];
}

SemanticConfusion::Stats SemanticConfusion::stats(const std::vector<bool>& ignored) const {
  // Zeroing the ignored ground-truth columns drops the points the reference filters out.
  Stats s;
  s.tp.assign(static_cast<std::size_t>(n_), 0.0);
  s.fp = s.tp;
  s.fn = s.tp;
  std::vector<double> row(static_cast<std::size_t>(n_), 0.0), col = row;
  for (int p = 0; p < n_; ++p) {
    for (int g = 0; g < n_; ++g) {
      if (ignored[static_cast<std::size_t>(g)]) continue;
      const double v = static_cast<double>(at(p, g));
      row[static_cast<std::size_t>(p)] += v;
      col[static_cast<std::size_t>(g)] += v;
      if (p == g) s.tp[static_cast<std::size_t>(p)] = v;
    }
  }
  for (std::size_t c = 0; c < s.tp.size(); ++c) {
    s.fp[c] = row[c] - s.tp[c];
    s.fn[c] = col[c] - s.tp[c];
  }
  return s;
}

}  // namespace pls4d::metrics
