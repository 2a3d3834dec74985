#include "pls4d/service/options.hpp"

#include <fstream>
#include <set>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "pls4d/core/error.hpp"
#include "pls4d/core/paths.hpp"
#include "pls4d/service/logging.hpp"

namespace pls4d::service {

void addCommonOptions(CLI::App& app, CommonCli& cli) {
  app.add_option("--config", cli.config_file, "services YAML (default: config/services.yaml)");
  app.add_option("--sensor", cli.sensor_id, "sensor id: message key and DDS partition");
  app.add_option("--domain", cli.domain, "DDS domain id")->check(CLI::Range(0, 232));
  app.add_option("--log-level", cli.log_level, "trace, debug, info, warn, error or off");
}

CommonOptions parseCommonOptions(const std::string& yaml_text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw Error(ErrorCode::kConfig, source, std::string("invalid YAML: ") + e.what());
  }
  const YAML::Node node = root["common"];
  if (!node || !node.IsMap()) throw Error(ErrorCode::kConfig, source + ": common", "missing or not a map");
  static const std::set<std::string> known = {"sensor_id", "domain", "log_level", "publish_timing"};
  for (const auto& kv : node) {
    const auto key = kv.first.as<std::string>();
    if (known.count(key) == 0) throw Error(ErrorCode::kConfig, source + ": common." + key, "unknown key");
  }
  CommonOptions o;
  try {
    if (node["sensor_id"]) o.sensor_id = node["sensor_id"].as<std::string>();
    if (node["domain"]) {
      const auto d = node["domain"].as<std::int64_t>();
      if (d < 0 || d > 232) throw Error(ErrorCode::kConfig, source + ": common.domain", "must be 0..232");
      o.domain = static_cast<std::uint32_t>(d);
    }
    if (node["log_level"]) o.log_level = node["log_level"].as<std::string>();
    if (node["publish_timing"]) o.publish_timing = node["publish_timing"].as<bool>();
  } catch (const YAML::Exception& e) {
    throw Error(ErrorCode::kConfig, source + ": common", std::string("bad value: ") + e.what());
  }
  if (o.sensor_id.empty() || o.sensor_id.size() > 64)
    throw Error(ErrorCode::kConfig, source + ": common.sensor_id", "must be 1..64 characters");
  parseLogLevel(o.log_level, source + ": common.log_level");
  return o;
}

CommonOptions loadCommonOptions(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error(ErrorCode::kIo, path, "cannot open services configuration");
  std::stringstream ss;
  ss << in.rdbuf();
  return parseCommonOptions(ss.str(), path);
}

CommonOptions resolveCommonOptions(const CommonCli& cli) {
  CommonOptions o = loadCommonOptions(cli.config_file.empty() ? configPath("services.yaml") : cli.config_file);
  if (!cli.sensor_id.empty()) o.sensor_id = cli.sensor_id;
  if (cli.domain >= 0) o.domain = static_cast<std::uint32_t>(cli.domain);
  if (!cli.log_level.empty()) {
    parseLogLevel(cli.log_level, "--log-level");
    o.log_level = cli.log_level;
  }
  return o;
}

}  // namespace pls4d::service
