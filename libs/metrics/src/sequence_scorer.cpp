#include "pls4d/metrics/sequence_scorer.hpp"

#include <string>

namespace pls4d::metrics {

SequenceScorer::SequenceScorer(const LabelConfig& labels, const MetricsOptions& options, SequenceId id)
    : id_(std::move(id)), evaluator_(labels, options) {}

bool SequenceScorer::addTruth(FrameIndex frame, std::vector<std::uint32_t> labels) {
  truth_[frame] = std::move(labels);
  return scoreIfPaired(frame);
}

bool SequenceScorer::addPrediction(FrameIndex frame, std::vector<std::uint32_t> labels) {
  predictions_[frame] = std::move(labels);
  return scoreIfPaired(frame);
}

bool SequenceScorer::scoreIfPaired(FrameIndex frame) {
  const auto g = truth_.find(frame);
  const auto p = predictions_.find(frame);
  if (g == truth_.end() || p == predictions_.end()) return false;
  const std::vector<std::uint32_t> gt = std::move(g->second), pred = std::move(p->second);
  truth_.erase(g);  // before scoring: a frame that throws is not kept for a retry
  predictions_.erase(p);
  const std::string name = "sequence " + id_ + " frame " + std::to_string(frame);
  evaluator_.addFrame(id_, gt, pred, "ground truth of " + name, "prediction of " + name);
  return true;
}

}  // namespace pls4d::metrics
