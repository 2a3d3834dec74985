#pragma once
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "pls4d/core/ids.hpp"
#include "pls4d/metrics/class_set.hpp"
#include "pls4d/metrics/label_pair_table.hpp"
#include "pls4d/metrics/semantic_confusion.hpp"

namespace pls4d::metrics {

// LSTQ of the paper (Sec. 4, Eq. 2-4) with the semantics of the authors' evaluator.
struct LstqResult {
  double lstq = 0.0;        // sqrt(S_assoc * S_cls)
  double s_assoc = 0.0;     // association score over all ground-truth thing tubes
  double s_cls = 0.0;       // mean IoU over classes with non-zero union (class 0 included)
  double iou_things = 0.0;  // mean IoU of the thing classes
  double iou_stuff = 0.0;   // mean IoU of the stuff classes
  std::vector<double> assoc_per_class;      // per learning class (0 where it has no tubes)
  std::vector<double> iou_per_class;        // per learning class
  std::vector<std::uint64_t> tubes_per_class;
};

// Ground-truth tubes are (sequence, class, instance id) over segments with more than
// min_inst_points points per frame; predicted tubes are (sequence, id), class-agnostic.
class LstqAccumulator {
 public:
  LstqAccumulator(ClassSet classes, std::uint32_t min_inst_points);
  // `pairs` classified; ground-truth-ignored pairs are skipped here.
  void add(const SequenceId& sequence, const std::vector<LabelPair>& pairs);
  // As if this accumulator had also seen `other`'s frames (after its own).
  void merge(const LstqAccumulator& other);
  // `confusion` gives S_cls (kept once for all metrics by the Evaluator).
  LstqResult result(const SemanticConfusion& confusion) const;

 private:
  struct GtTube {
    std::uint32_t id = 0;
    std::uint64_t size = 0;
    std::unordered_map<std::uint32_t, std::uint64_t> intersections;  // pred id -> points
  };
  struct ClassTubes {
    std::vector<GtTube> tubes;  // in order of first appearance, as the reference iterates
    std::unordered_map<std::uint32_t, std::uint32_t> index;
  };
  struct SequenceState {
    SequenceId id;
    std::vector<std::uint32_t> pred_ids;  // in order of first appearance
    std::vector<std::uint64_t> pred_sizes;
    std::unordered_map<std::uint32_t, std::uint32_t> pred_index;
    std::vector<ClassTubes> classes;
  };
  SequenceState& state(const SequenceId& sequence);
  static GtTube& tube(ClassTubes& c, std::uint32_t id);
  static std::uint32_t predSlot(SequenceState& s, std::uint32_t id);

  ClassSet classes_;
  std::uint32_t min_inst_points_;
  std::vector<SequenceState> sequences_;  // in order of first appearance
  std::unordered_map<SequenceId, std::size_t> sequence_index_;
};

}  // namespace pls4d::metrics
