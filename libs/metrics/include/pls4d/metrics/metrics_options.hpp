#pragma once
#include <cstdint>
#include <string>

namespace pls4d::metrics {

// Evaluator settings; the values live in config/metrics.yaml. Defaults equal the reference
// evaluators' (see README.md), so numbers compare with published tables.
struct MetricsOptions {
  // LSTQ: a ground-truth segment of one frame joins its tube only with MORE than this many
  // points (Panoptic4DEval, default 50). 0 makes ground truth score S_assoc = 1 against itself.
  std::uint32_t min_inst_points = 50;
  // Single-scan PQ: unmatched segments count as FP/FN only from this many points.
  std::uint32_t panoptic_min_points = 50;
  // MOTSA/PTQ: ground-truth thing and predicted segments need at least this many points.
  std::uint32_t mots_min_points = 50;
  // MOTSA/PTQ: predicted instance ids from this value on are thing segments (the reference's
  // output offset: ids below it are treated as "no instance").
  std::uint32_t mots_min_pred_instance_id = 20;
};

// Reads the options from a YAML file (sections lstq, panoptic, mots). Throws pls4d::Error
// (kIo, kConfig) naming the file and the key at fault.
MetricsOptions loadMetricsOptions(const std::string& path);
// Parses YAML text; `source` names it in errors.
MetricsOptions parseMetricsOptions(const std::string& yaml_text, const std::string& source);
// config/metrics.yaml of the default configuration folder.
MetricsOptions loadDefaultMetricsOptions();

}  // namespace pls4d::metrics
