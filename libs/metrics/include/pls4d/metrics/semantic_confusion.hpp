#pragma once
#include <cstdint>
#include <vector>

#include "pls4d/metrics/label_pair_table.hpp"

namespace pls4d::metrics {

// Point confusion matrix of learning classes (rows = prediction, columns = ground truth), as
// both reference evaluators keep it. Ignored ground-truth classes are dropped when reading.
class SemanticConfusion {
 public:
  explicit SemanticConfusion(int num_classes = 20);
  void add(const std::vector<LabelPair>& pairs);
  void merge(const SemanticConfusion& other);
  int numClasses() const { return n_; }
  std::uint64_t at(int pred, int gt) const { return m_[static_cast<std::size_t>(pred * n_ + gt)]; }

  struct Stats {
    std::vector<double> tp, fp, fn;  // per class, ignored gt columns zeroed
  };
  Stats stats(const std::vector<bool>& ignored) const;

 private:
  int n_;
  std::vector<std::uint64_t> m_;
};

}  // namespace pls4d::metrics
