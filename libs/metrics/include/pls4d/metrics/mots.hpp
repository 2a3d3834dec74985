#pragma once
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "pls4d/core/ids.hpp"
#include "pls4d/metrics/class_set.hpp"
#include "pls4d/metrics/label_pair_table.hpp"

namespace pls4d::metrics {

// MOTSA / sMOTSA / MOTSP (Voigtlaender et al., MOTS) and PTQ / sPTQ (Hurtado et al., MOPT)
// with the semantics of the evaluator bundled with 4D-PLS.
struct MotsResult {
  // Means over the thing classes.
  double motsa = 0.0, smotsa = 0.0, motsp = 0.0;
  // Means over things, stuff and all included classes.
  double ptq_things = 0.0, ptq_stuff = 0.0, ptq = 0.0;
  double sptq_things = 0.0, sptq_stuff = 0.0, sptq = 0.0;
  // Per learning class (stuff: IDS 0; MOTSA etc. only meaningful for things).
  std::vector<std::uint64_t> tp, fp, fn, ids;
  std::vector<double> iou_sum, soft_ids;
  std::vector<double> precision, recall, motsa_per_class, smotsa_per_class, motsp_per_class;
  std::vector<double> ptq_per_class, sptq_per_class;
};

// Per frame: one ground-truth segment per stuff class and per thing (class, id) with at least
// min_points points; predicted thing segments are ids >= min_pred_instance_id with at least
// min_points points, class = majority class of their points; the remaining predicted points
// form one segment per stuff class. Match: same class and IoU > 0.5 (void not in the union).
class MotsAccumulator {
 public:
  MotsAccumulator(ClassSet classes, std::uint32_t min_points, std::uint32_t min_pred_instance_id);
  void add(const SequenceId& sequence, const std::vector<LabelPair>& pairs);
  // Exact when `other` saw other sequences or later frames of the same ones.
  void merge(const MotsAccumulator& other);
  MotsResult result() const;

 private:
  // Only what ID switches need: the first and last matched prediction of each track.
  struct Track {
    bool matched = false;
    std::uint64_t first_pred = 0, last_pred = 0;  // (id << 8 | class) of the match
    double first_iou = 0.0;
  };
  using TrackMap = std::unordered_map<std::uint64_t, Track>;  // (class << 32 | id)
  void addSwitch(int cls, double iou);

  ClassSet classes_;
  std::uint32_t min_points_, min_pred_id_;
  std::vector<std::uint64_t> tp_, fp_, fn_, ids_;
  std::vector<double> iou_sum_, soft_ids_;
  std::unordered_map<SequenceId, TrackMap> tracks_;
};

}  // namespace pls4d::metrics
