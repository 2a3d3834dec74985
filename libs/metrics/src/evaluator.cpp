#include "pls4d/metrics/evaluator.hpp"

#include <sstream>

#include "pls4d/core/error.hpp"

namespace pls4d::metrics {
namespace {

// The first point carrying `raw` semantic id (only on the error path).
std::size_t firstPointWith(const std::uint32_t* labels, std::size_t n, std::uint32_t raw) {
  for (std::size_t i = 0; i < n; ++i)
    if ((labels[i] & 0xFFFFu) == raw) return i;
  return 0;
}

}  // namespace

MetricSet MetricSet::parse(const std::string& list, const std::string& where) {
  MetricSet m{false, false, false};
  std::stringstream ss(list);
  std::string word;
  while (std::getline(ss, word, ',')) {
    if (word == "lstq") m.lstq = true;
    else if (word == "pq") m.panoptic = true;
    else if (word == "mots") m.mots = true;
    else throw Error(ErrorCode::kInvalidArgument, where, "unknown metric '" + word + "' (expected lstq, pq, mots)");
  }
  if (!m.lstq && !m.panoptic && !m.mots) throw Error(ErrorCode::kInvalidArgument, where, "no metric selected");
  return m;
}

Evaluator::Evaluator(const LabelConfig& labels, MetricsOptions options, MetricSet metrics)
    : lut_(labels.learningLut()),
      label_source_(labels.source()),
      classes_(ClassSet::from(labels)),
      options_(options),
      metrics_(metrics),
      confusion_(classes_.num_classes),
      lstq_(classes_, options.min_inst_points),
      panoptic_(classes_, options.panoptic_min_points),
      mots_(classes_, options.mots_min_points, options.mots_min_pred_instance_id) {}

void Evaluator::addFrame(const SequenceId& sequence, const std::uint32_t* gt, const std::uint32_t* pred, std::size_t n,
                         const std::string& gt_where, const std::string& pred_where) {
  table_.build(gt, pred, n);
  const auto [bad_gt, bad_pred] = table_.classify(lut_, LabelConfig::kUnknown);
  if (bad_gt >= 0 || bad_pred >= 0) {
    const bool in_gt = bad_gt >= 0;
    const auto& p = table_.pairs()[static_cast<std::size_t>(in_gt ? bad_gt : bad_pred)];
    const std::uint32_t raw = (in_gt ? p.gt : p.pred) & 0xFFFFu;
    const std::size_t at = firstPointWith(in_gt ? gt : pred, n, raw);
    throw Error(ErrorCode::kFormat, in_gt ? gt_where : pred_where,
                "unknown label id " + std::to_string(raw) + " at point " + std::to_string(at) +
                    " (not in learning_map of " + label_source_ + ")");
  }
  const auto& pairs = table_.pairs();
  confusion_.add(pairs);
  if (metrics_.lstq) lstq_.add(sequence, pairs);
  if (metrics_.panoptic) panoptic_.add(pairs);
  if (metrics_.mots) mots_.add(sequence, pairs);
  ++frames_;
  points_ += n;
}

void Evaluator::addFrame(const SequenceId& sequence, const std::vector<std::uint32_t>& gt,
                         const std::vector<std::uint32_t>& pred, const std::string& gt_where,
                         const std::string& pred_where) {
  if (gt.size() != pred.size()) {
    throw Error(ErrorCode::kMismatch, pred_where,
                std::to_string(pred.size()) + " labels for " + std::to_string(gt.size()) + " ground-truth points (" +
                    gt_where + ")");
  }
  addFrame(sequence, gt.data(), pred.data(), gt.size(), gt_where, pred_where);
}

void Evaluator::merge(const Evaluator& other) {
  const bool same = lut_ == other.lut_ && options_.min_inst_points == other.options_.min_inst_points &&
                    options_.panoptic_min_points == other.options_.panoptic_min_points &&
                    options_.mots_min_points == other.options_.mots_min_points &&
                    options_.mots_min_pred_instance_id == other.options_.mots_min_pred_instance_id &&
                    metrics_.lstq == other.metrics_.lstq && metrics_.panoptic == other.metrics_.panoptic &&
                    metrics_.mots == other.metrics_.mots;
  if (!same) throw Error(ErrorCode::kInvalidArgument, "Evaluator::merge", "label maps, options or metric sets differ");
  confusion_.merge(other.confusion_);
  lstq_.merge(other.lstq_);
  panoptic_.merge(other.panoptic_);
  mots_.merge(other.mots_);
  frames_ += other.frames_;
  points_ += other.points_;
}

EvalSummary Evaluator::summary() const {
  EvalSummary s;
  s.frames = frames_;
  s.points = points_;
  s.class_names = classes_.names;
  for (int c = 0; c < classes_.num_classes; ++c) s.thing.push_back(classes_.isThing(c));
  if (metrics_.lstq) s.lstq = lstq_.result(confusion_);
  if (metrics_.panoptic) s.panoptic = panoptic_.result(confusion_);
  if (metrics_.mots) s.mots = mots_.result();
  return s;
}

}  // namespace pls4d::metrics
