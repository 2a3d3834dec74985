#include "pls4d/metrics/metrics_options.hpp"

#include <fstream>
#include <sstream>

#include "pls4d/core/error.hpp"
#include "pls4d/core/paths.hpp"
#include "pls4d/core/yaml_section.hpp"

namespace pls4d::metrics {
namespace {

// A point count at section.key, 0..2^32-1, or `fallback` when the key is absent.
std::uint32_t count(yaml::YamlSection& s, const std::string& key, std::uint32_t fallback) {
  const auto v = s.get<long long>(key, fallback);
  s.inRange<long long>(key, v, 0, 0xFFFFFFFFll);
  return static_cast<std::uint32_t>(v);
}

}  // namespace

// Every section and key is optional (the defaults are the evaluators'); unknown and repeated
// keys are errors, so a typo cannot silently keep a default.
MetricsOptions parseMetricsOptions(const std::string& yaml_text, const std::string& source) {
  const YAML::Node root = yaml::parseYaml(yaml_text, source, true);
  auto top = yaml::YamlSection::topLevel(root, source);
  MetricsOptions o;
  if (root["lstq"]) {
    auto s = top.section("lstq");
    o.min_inst_points = count(s, "min_inst_points", o.min_inst_points);
    s.rejectUnknown();
  }
  if (root["panoptic"]) {
    auto s = top.section("panoptic");
    o.panoptic_min_points = count(s, "min_points", o.panoptic_min_points);
    s.rejectUnknown();
  }
  if (root["mots"]) {
    auto s = top.section("mots");
    o.mots_min_points = count(s, "min_points", o.mots_min_points);
    o.mots_min_pred_instance_id = count(s, "min_pred_instance_id", o.mots_min_pred_instance_id);
    s.rejectUnknown();
  }
  top.rejectUnknown();
  return o;
}

MetricsOptions loadMetricsOptions(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error(ErrorCode::kIo, path, "cannot open metrics configuration");
  std::stringstream ss;
  ss << in.rdbuf();
  return parseMetricsOptions(ss.str(), path);
}

MetricsOptions loadDefaultMetricsOptions() { return loadMetricsOptions(configPath("metrics.yaml")); }

}  // namespace pls4d::metrics
