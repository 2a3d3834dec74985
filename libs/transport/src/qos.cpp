#include "pls4d/transport/qos.hpp"

#include <fstream>
#include <sstream>

#include "pls4d/core/error.hpp"
#include "pls4d/core/paths.hpp"
#include "pls4d/core/yaml_section.hpp"

namespace pls4d::transport {
namespace {

// An optional sample limit: -1 (unlimited, the default) or 1..1000000.
std::int32_t limit(yaml::YamlSection& s, const std::string& key) {
  const auto v = s.get<std::int64_t>(key, -1);
  if (v == 0 || v < -1 || v > 1'000'000) throw Error(ErrorCode::kConfig, s.where(key), "must be -1 (unlimited) or 1..1000000");
  return static_cast<std::int32_t>(v);
}

QosProfile parseProfile(yaml::YamlSection s) {
  QosProfile p;
  const auto rel = s.get<std::string>("reliability");
  if (rel == "reliable") p.reliability = Reliability::kReliable;
  else if (rel == "best_effort") p.reliability = Reliability::kBestEffort;
  else throw Error(ErrorCode::kConfig, s.where("reliability"), "'" + rel + "' is not reliable or best_effort");
  const auto hist = s.get<std::string>("history");
  if (hist == "keep_all") p.history = History::kKeepAll;
  else if (hist == "keep_last") p.history = History::kKeepLast;
  else throw Error(ErrorCode::kConfig, s.where("history"), "'" + hist + "' is not keep_all or keep_last");
  if (p.history == History::kKeepLast) {
    const auto depth = s.get<std::int64_t>("depth");  // keep_last needs it
    s.inRange<std::int64_t>("depth", depth, 1, 100000);
    p.depth = static_cast<std::int32_t>(depth);
  } else {
    s.get<std::int64_t>("depth", 1);  // allowed, unused by keep_all
  }
  p.max_samples = limit(s, "max_samples");
  p.max_instances = limit(s, "max_instances");
  p.max_samples_per_instance = limit(s, "max_samples_per_instance");
  p.max_blocking_time_ms = s.get<std::int64_t>("max_blocking_time_ms", p.max_blocking_time_ms);
  s.inRange<std::int64_t>("max_blocking_time_ms", p.max_blocking_time_ms, 0, 3'600'000);
  const auto d = s.get<std::string>("durability", "volatile");
  if (d == "volatile") p.durability = Durability::kVolatile;
  else if (d == "transient_local") p.durability = Durability::kTransientLocal;
  else throw Error(ErrorCode::kConfig, s.where("durability"), "'" + d + "' is not volatile or transient_local");
  p.durable_depth = s.get<std::int32_t>("durable_depth", p.durable_depth);
  s.inRange<std::int32_t>("durable_depth", p.durable_depth, 1, 1000);
  p.liveliness_lease_ms = s.get<std::int64_t>("liveliness_lease_ms", p.liveliness_lease_ms);
  s.inRange<std::int64_t>("liveliness_lease_ms", p.liveliness_lease_ms, 0, 3'600'000);
  s.rejectUnknown();
  if (p.max_samples > 0 && p.max_samples_per_instance > p.max_samples)
    throw Error(ErrorCode::kConfig, s.where("max_samples_per_instance"), "larger than max_samples");
  const std::int32_t cache = p.max_samples_per_instance > 0 ? p.max_samples_per_instance : p.max_samples;
  if (p.durability == Durability::kTransientLocal && cache > 0 && p.durable_depth > cache)
    throw Error(ErrorCode::kConfig, s.where("durable_depth"),
                "larger than a reader's cache (" + std::to_string(cache) +
                    " samples): a late reader would get only that many of them");
  if (p.history == History::kKeepAll && p.reliability == Reliability::kReliable && p.max_samples == -1)
    throw Error(ErrorCode::kConfig, s.where("max_samples"),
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
  const YAML::Node root = yaml::parseYaml(yaml_text, source);
  auto top = yaml::YamlSection::topLevel(root, source);
  TransportConfig config;
  const yaml::YamlSection profiles = top.section("profiles");  // checks the names: a mapping, no repeats
  for (const auto& kv : top.get<YAML::Node>("profiles")) {
    const std::string& name = kv.first.Scalar();
    config.profiles[name] = parseProfile(yaml::YamlSection(kv.second, profiles.where(name)));
  }
  if (root["topics"]) {
    const yaml::YamlSection topics = top.section("topics");
    for (const auto& kv : top.get<YAML::Node>("topics")) {
      const std::string& key = kv.first.Scalar();
      yaml::YamlSection t(kv.second, topics.where(key));
      TopicConfig topic{t.get<std::string>("name"), t.get<std::string>("profile"), t.get<bool>("partitioned", true)};
      t.rejectUnknown();
      if (config.profiles.count(topic.profile) == 0)
        throw Error(ErrorCode::kConfig, t.where("profile"), "unknown profile '" + topic.profile + "'");
      config.topics[key] = topic;
    }
  }
  top.rejectUnknown();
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
