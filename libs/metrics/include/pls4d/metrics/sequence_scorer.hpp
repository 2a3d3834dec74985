#pragma once
#include <cstdint>
#include <map>
#include <vector>

#include "pls4d/metrics/evaluator.hpp"

namespace pls4d::metrics {

// The metrics sink's scoring of one sequence: ground truth and predictions arrive apart, in
// any order; a frame is scored as soon as both of its halves are in.
class SequenceScorer {
 public:
  SequenceScorer(const LabelConfig& labels, const MetricsOptions& options, SequenceId id);

  // Each returns whether the frame was scored by this call. A frame whose scoring throws
  // (pls4d::Error of Evaluator::addFrame, naming the frame) is dropped, never retried, so one
  // bad frame spoils no other.
  bool addTruth(FrameIndex frame, std::vector<std::uint32_t> labels);
  bool addPrediction(FrameIndex frame, std::vector<std::uint32_t> labels);

  const SequenceId& id() const { return id_; }
  EvalSummary summary() const { return evaluator_.summary(); }
  // Frames that have one half only.
  std::size_t waiting() const { return truth_.size() + predictions_.size(); }

 private:
  bool scoreIfPaired(FrameIndex frame);

  SequenceId id_;
  Evaluator evaluator_;
  std::map<FrameIndex, std::vector<std::uint32_t>> truth_, predictions_;
};

}  // namespace pls4d::metrics
