#include "pls4d/service/stage_service_options.hpp"

#include <filesystem>
#include <set>

#include <yaml-cpp/yaml.h>

#include "pls4d/core/error.hpp"

namespace pls4d::service {
namespace {

void checkKeys(const YAML::Node& node, const std::set<std::string>& keys, const std::string& where) {
  for (const auto& kv : node) {
    const auto key = kv.first.as<std::string>();
    if (!keys.count(key)) throw Error(ErrorCode::kConfig, where + "." + key, "unknown key");
  }
}

YAML::Node section(const YAML::Node& node, const std::string& key, const std::string& where) {
  const YAML::Node v = node[key];
  if (!v || !v.IsMap()) throw Error(ErrorCode::kConfig, where + "." + key, "missing section");
  return v;
}

template <typename T>
T number(const YAML::Node& node, const std::string& key, const std::string& where, T min) {
  const YAML::Node v = node[key];
  if (!v || !v.IsScalar()) throw Error(ErrorCode::kConfig, where + "." + key, "missing or not a scalar");
  T value{};
  try {
    value = v.as<T>();
  } catch (const YAML::Exception&) {
    throw Error(ErrorCode::kConfig, where + "." + key, "not a number: '" + v.Scalar() + "'");
  }
  if (!(value >= min)) throw Error(ErrorCode::kConfig, where + "." + key, "must be at least " + std::to_string(min));
  return value;
}

}  // namespace

StageServiceOptions loadStageServiceOptions(const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) throw Error(ErrorCode::kIo, path, "cannot open stage service options");
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw Error(ErrorCode::kConfig, path, std::string("YAML syntax: ") + e.what());
  }
  const std::string where = path + ": stage_services";
  const YAML::Node node = root["stage_services"];
  if (!node || !node.IsMap()) throw Error(ErrorCode::kConfig, where, "missing section");
  checkKeys(node, {"wait_for_readers_s", "volume_sampler", "inference"}, where);
  StageServiceOptions o;
  o.wait_for_readers_s = number<double>(node, "wait_for_readers_s", where, 0.0);
  const YAML::Node sampler = section(node, "volume_sampler", where);
  checkKeys(sampler, {"feedback_timeout_ms"}, where + ".volume_sampler");
  o.feedback_timeout_ms = number<int>(sampler, "feedback_timeout_ms", where + ".volume_sampler", 0);
  const YAML::Node inference = section(node, "inference", where);
  checkKeys(inference, {"ground_truth_timeout_ms"}, where + ".inference");
  o.ground_truth_timeout_ms = number<int>(inference, "ground_truth_timeout_ms", where + ".inference", 0);
  return o;
}

}  // namespace pls4d::service
