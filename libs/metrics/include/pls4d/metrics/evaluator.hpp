#pragma once
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "pls4d/core/ids.hpp"
#include "pls4d/core/label_config.hpp"
#include "pls4d/metrics/lstq.hpp"
#include "pls4d/metrics/metrics_options.hpp"
#include "pls4d/metrics/mots.hpp"
#include "pls4d/metrics/panoptic_quality.hpp"

namespace pls4d::metrics {

// Which metric families an Evaluator computes.
struct MetricSet {
  bool lstq = true;
  bool panoptic = true;
  bool mots = true;
  // "lstq,pq,mots" (any subset); throws kInvalidArgument naming `where` for other words.
  static MetricSet parse(const std::string& list, const std::string& where = "--metrics");
};

struct EvalSummary {
  std::uint64_t frames = 0;
  std::uint64_t points = 0;
  std::vector<std::string> class_names;  // per learning class
  std::vector<bool> thing;               // per learning class
  std::optional<LstqResult> lstq;
  std::optional<PanopticResult> panoptic;
  std::optional<MotsResult> mots;
};

// The streaming evaluator: add frames one by one (raw 32-bit SemanticKITTI labels as in the
// files), read a summary at any moment, merge accumulators that saw other frames. State grows
// with the number of segments and tubes, not with points x frames. Not thread-safe.
class Evaluator {
 public:
  explicit Evaluator(const LabelConfig& labels, MetricsOptions options = {}, MetricSet metrics = {});

  // Throws pls4d::Error: kMismatch when the sizes differ, kFormat naming `gt_where` or
  // `pred_where` (file names, say) for a semantic id absent from learning_map.
  void addFrame(const SequenceId& sequence, const std::uint32_t* gt, const std::uint32_t* pred, std::size_t n,
                const std::string& gt_where = "ground truth", const std::string& pred_where = "prediction");
  void addFrame(const SequenceId& sequence, const std::vector<std::uint32_t>& gt,
                const std::vector<std::uint32_t>& pred, const std::string& gt_where = "ground truth",
                const std::string& pred_where = "prediction");
  // Equal to one evaluator that saw this one's frames and then other's. Throws
  // kInvalidArgument when classes, options or metric sets differ.
  void merge(const Evaluator& other);
  EvalSummary summary() const;

  const MetricsOptions& options() const { return options_; }
  const MetricSet& metrics() const { return metrics_; }

 private:
  std::vector<std::uint8_t> lut_;
  std::string label_source_;
  ClassSet classes_;
  MetricsOptions options_;
  MetricSet metrics_;
  SemanticConfusion confusion_;
  LstqAccumulator lstq_;
  PanopticAccumulator panoptic_;
  MotsAccumulator mots_;
  LabelPairTable table_;  // scratch, reused between frames
  std::uint64_t frames_ = 0, points_ = 0;
};

}  // namespace pls4d::metrics
