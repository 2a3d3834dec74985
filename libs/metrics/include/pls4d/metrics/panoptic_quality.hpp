#pragma once
#include <cstdint>
#include <vector>

#include "pls4d/metrics/class_set.hpp"
#include "pls4d/metrics/label_pair_table.hpp"
#include "pls4d/metrics/semantic_confusion.hpp"

namespace pls4d::metrics {

// Single-scan panoptic quality (Kirillov et al.; the official evaluate_panoptic semantics).
struct PanopticResult {
  double pq = 0.0, sq = 0.0, rq = 0.0;  // means over the included classes
  double pq_dagger = 0.0;               // PQ for things, IoU for stuff (Porzi et al.)
  double pq_things = 0.0, sq_things = 0.0, rq_things = 0.0;
  double pq_stuff = 0.0, sq_stuff = 0.0, rq_stuff = 0.0;
  double miou = 0.0;  // mean over the included classes (absent ones count as 0)
  std::vector<double> pq_per_class, sq_per_class, rq_per_class, iou_per_class;
  std::vector<std::uint64_t> tp, fp, fn;
};

// Segments are per frame and class: the full 32-bit label is the instance. A match needs
// IoU > 0.5; unmatched segments are FP/FN only from min_points points.
class PanopticAccumulator {
 public:
  PanopticAccumulator(ClassSet classes, std::uint32_t min_points);
  void add(const std::vector<LabelPair>& pairs);
  void merge(const PanopticAccumulator& other);
  PanopticResult result(const SemanticConfusion& confusion) const;

 private:
  ClassSet classes_;
  std::uint32_t min_points_;
  std::vector<std::uint64_t> tp_, fp_, fn_;
  std::vector<double> iou_sum_;
};

}  // namespace pls4d::metrics
