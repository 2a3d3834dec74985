#include "pls4d/metrics/metrics_options.hpp"

#include <fstream>
#include <set>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "pls4d/core/error.hpp"
#include "pls4d/core/paths.hpp"

namespace pls4d::metrics {
namespace {

// A non-negative integer at section.key, or the default when the key is absent; unknown keys
// are errors so a typo cannot silently keep a default.
void readCount(const YAML::Node& section, const std::string& name, const std::string& key,
               const std::string& source, std::uint32_t& value) {
  const YAML::Node node = section[key];
  if (!node) return;
  const std::string where = source + ": " + name + "." + key;
  long long v = 0;
  try {
    v = node.as<long long>();
  } catch (const YAML::Exception&) {
    throw Error(ErrorCode::kConfig, where, "not an integer: '" + (node.IsScalar() ? node.Scalar() : "<non-scalar>") + "'");
  }
  if (v < 0 || v > 0xFFFFFFFFll) throw Error(ErrorCode::kConfig, where, "must be in 0..4294967295, got " + std::to_string(v));
  value = static_cast<std::uint32_t>(v);
}

void checkKeys(const YAML::Node& section, const std::string& name, const std::set<std::string>& allowed,
               const std::string& source) {
  if (!section.IsMap()) throw Error(ErrorCode::kConfig, source + ": " + name, "section must be a mapping");
  for (const auto& kv : section) {
    const auto k = kv.first.as<std::string>();
    if (!allowed.count(k)) throw Error(ErrorCode::kConfig, source + ": " + name + "." + k, "unknown key");
  }
}

}  // namespace

MetricsOptions parseMetricsOptions(const std::string& yaml_text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw Error(ErrorCode::kConfig, source, std::string("YAML syntax: ") + e.what());
  }
  MetricsOptions o;
  if (root.IsNull()) return o;
  if (!root.IsMap()) throw Error(ErrorCode::kConfig, source, "top level must be a mapping");
  checkKeys(root, "<top>", {"lstq", "panoptic", "mots"}, source);
  if (const auto s = root["lstq"]) {
    checkKeys(s, "lstq", {"min_inst_points"}, source);
    readCount(s, "lstq", "min_inst_points", source, o.min_inst_points);
  }
  if (const auto s = root["panoptic"]) {
    checkKeys(s, "panoptic", {"min_points"}, source);
    readCount(s, "panoptic", "min_points", source, o.panoptic_min_points);
  }
  if (const auto s = root["mots"]) {
    checkKeys(s, "mots", {"min_points", "min_pred_instance_id"}, source);
    readCount(s, "mots", "min_points", source, o.mots_min_points);
    readCount(s, "mots", "min_pred_instance_id", source, o.mots_min_pred_instance_id);
  }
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
