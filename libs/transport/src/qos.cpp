#include "pls4d/transport/qos.hpp"

#include <fstream>
#include <set>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "pls4d/core/error.hpp"
#include "pls4d/core/paths.hpp"

namespace pls4d::transport {
namespace {

void rejectUnknownKeys(const YAML::Node& node, const std::set<std::string>& known, const std::string& where) {
  for (const auto& kv : node) {
    const auto key = kv.first.as<std::string>();
    if (known.count(key) == 0) throw Error(ErrorCode::kConfig, where + "." + key, "unknown key");
  }
}

template <typename T>
T scalar(const YAML::Node& node, const std::string& where) {
  try {
    return node.as<T>();
  } catch (const YAML::Exception&) {
    throw Error(ErrorCode::kConfig, where, "cannot read '" + YAML::Dump(node) + "' as a value of the expected type");
  }
}

std::int32_t limit(const YAML::Node& node, const std::string& where) {
  const auto v = scalar<std::int64_t>(node, where);
  if (v == 0 || v < -1 || v > 1'000'000) throw Error(ErrorCode::kConfig, where, "must be -1 (unlimited) or 1..1000000");
  return static_cast<std::int32_t>(v);
}

QosProfile parseProfile(const YAML::Node& node, const std::string& where) {
  if (!node.IsMap()) throw Error(ErrorCode::kConfig, where, "a profile must be a map");
  rejectUnknownKeys(node,
                    {"reliability", "history", "depth", "max_samples", "max_instances", "max_samples_per_instance",
                     "max_blocking_time_ms", "durability"},
                    where);
  QosProfile p;
  for (const char* required : {"reliability", "history"})
    if (!node[required]) throw Error(ErrorCode::kConfig, where + "." + required, "missing");
  const auto rel = scalar<std::string>(node["reliability"], where + ".reliability");
  if (rel == "reliable") p.reliability = Reliability::kReliable;
  else if (rel == "best_effort") p.reliability = Reliability::kBestEffort;
  else throw Error(ErrorCode::kConfig, where + ".reliability", "'" + rel + "' is not reliable or best_effort");
  const auto hist = scalar<std::string>(node["history"], where + ".history");
  if (hist == "keep_all") p.history = History::kKeepAll;
  else if (hist == "keep_last") p.history = History::kKeepLast;
  else throw Error(ErrorCode::kConfig, where + ".history", "'" + hist + "' is not keep_all or keep_last");
  if (p.history == History::kKeepLast) {
    if (!node["depth"]) throw Error(ErrorCode::kConfig, where + ".depth", "keep_last needs a depth");
    const auto depth = scalar<std::int64_t>(node["depth"], where + ".depth");
    if (depth < 1 || depth > 100000) throw Error(ErrorCode::kConfig, where + ".depth", "must be 1..100000");
    p.depth = static_cast<std::int32_t>(depth);
  }
  if (node["max_samples"]) p.max_samples = limit(node["max_samples"], where + ".max_samples");
  if (node["max_instances"]) p.max_instances = limit(node["max_instances"], where + ".max_instances");
  if (node["max_samples_per_instance"])
    p.max_samples_per_instance = limit(node["max_samples_per_instance"], where + ".max_samples_per_instance");
  if (node["max_blocking_time_ms"]) {
    p.max_blocking_time_ms = scalar<std::int64_t>(node["max_blocking_time_ms"], where + ".max_blocking_time_ms");
    if (p.max_blocking_time_ms < 0) throw Error(ErrorCode::kConfig, where + ".max_blocking_time_ms", "negative");
  }
  if (node["durability"]) {
    const auto d = scalar<std::string>(node["durability"], where + ".durability");
    if (d == "volatile") p.durability = Durability::kVolatile;
    else if (d == "transient_local") p.durability = Durability::kTransientLocal;
    else throw Error(ErrorCode::kConfig, where + ".durability", "'" + d + "' is not volatile or transient_local");
  }
  if (p.max_samples > 0 && p.max_samples_per_instance > p.max_samples)
    throw Error(ErrorCode::kConfig, where + ".max_samples_per_instance", "larger than max_samples");
  if (p.history == History::kKeepAll && p.reliability == Reliability::kReliable && p.max_samples == -1)
    throw Error(ErrorCode::kConfig, where + ".max_samples",
                "reliable keep_all needs a bound, otherwise a slow stage grows memory instead of applying "
                "backpressure");
  return p;
}

}  // namespace

const QosProfile& TransportConfig::profile(const std::string& name) const {
  const auto it = profiles.find(name);
  if (it == profiles.end()) throw Error(ErrorCode::kConfig, "qos profiles." + name, "no such profile");
  return it->second;
}

const TopicConfig& TransportConfig::topic(const std::string& key) const {
  const auto it = topics.find(key);
  if (it == topics.end()) throw Error(ErrorCode::kConfig, "qos topics." + key, "no such topic");
  return it->second;
}

TransportConfig parseTransportConfig(const std::string& yaml_text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw Error(ErrorCode::kConfig, source, std::string("invalid YAML: ") + e.what());
  }
  if (!root.IsMap()) throw Error(ErrorCode::kConfig, source, "top level must be a map");
  rejectUnknownKeys(root, {"profiles", "topics"}, source);
  if (!root["profiles"] || !root["profiles"].IsMap())
    throw Error(ErrorCode::kConfig, source + ": profiles", "missing or not a map");
  TransportConfig config;
  for (const auto& kv : root["profiles"]) {
    const auto name = kv.first.as<std::string>();
    config.profiles[name] = parseProfile(kv.second, source + ": profiles." + name);
  }
  if (root["topics"]) {
    if (!root["topics"].IsMap()) throw Error(ErrorCode::kConfig, source + ": topics", "not a map");
    for (const auto& kv : root["topics"]) {
      const auto key = kv.first.as<std::string>();
      const std::string where = source + ": topics." + key;
      if (!kv.second.IsMap()) throw Error(ErrorCode::kConfig, where, "a topic must be a map");
      rejectUnknownKeys(kv.second, {"name", "profile"}, where);
      for (const char* required : {"name", "profile"})
        if (!kv.second[required]) throw Error(ErrorCode::kConfig, where + "." + required, "missing");
      TopicConfig t{scalar<std::string>(kv.second["name"], where + ".name"),
                    scalar<std::string>(kv.second["profile"], where + ".profile")};
      if (config.profiles.count(t.profile) == 0)
        throw Error(ErrorCode::kConfig, where + ".profile", "unknown profile '" + t.profile + "'");
      config.topics[key] = t;
    }
  }
  return config;
}

TransportConfig loadTransportConfig(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error(ErrorCode::kIo, path, "cannot open QoS configuration");
  std::stringstream ss;
  ss << in.rdbuf();
  return parseTransportConfig(ss.str(), path);
}

TransportConfig loadDefaultTransportConfig() { return loadTransportConfig(configPath("qos.yaml")); }

}  // namespace pls4d::transport
