#include "pls4d/service/options.hpp"

#include <cstdlib>

#include "pls4d/core/error.hpp"
#include "pls4d/core/paths.hpp"
#include "pls4d/core/yaml_section.hpp"
#include "pls4d/service/logging.hpp"

namespace pls4d::service {

void addCommonOptions(CLI::App& app, CommonCli& cli) {
  app.add_option("--config", cli.config_file, "services YAML (default: config/services.yaml)");
  app.add_option("--sensor", cli.sensor_id, "sensor id: message key and DDS partition");
  app.add_option("--domain", cli.domain, "DDS domain id")->check(CLI::Range(0, 232));
  app.add_option("--log-level", cli.log_level, "trace, debug, info, warn, error or off");
  app.add_option("--state-dir", cli.state_dir,
                 "keep the service's progress here so that it resumes after a crash (scripts/launch: OUT/state)");
}

namespace {

CommonOptions readCommonOptions(const YAML::Node& root, const std::string& source) {
  yaml::YamlSection s = yaml::YamlSection::topLevel(root, source).section("common");
  const CommonOptions defaults;  // every key is optional
  CommonOptions o;
  o.sensor_id = s.get<std::string>("sensor_id", defaults.sensor_id);
  if (o.sensor_id.empty() || o.sensor_id.size() > 64)
    throw Error(ErrorCode::kConfig, s.where("sensor_id"), "must be 1..64 characters");
  const auto domain = s.get<std::int64_t>("domain", defaults.domain);
  s.inRange<std::int64_t>("domain", domain, 0, 232);
  o.domain = static_cast<std::uint32_t>(domain);
  o.log_level = s.get<std::string>("log_level", defaults.log_level);
  parseLogLevel(o.log_level, s.where("log_level"));
  o.publish_timing = s.get<bool>("publish_timing", defaults.publish_timing);
  o.state_dir = s.get<std::string>("state_dir", defaults.state_dir);
  const auto period = s.get<std::int64_t>("status_period_ms", defaults.status_period_ms);
  s.inRange<std::int64_t>("status_period_ms", period, 0, 3'600'000);
  o.status_period_ms = static_cast<std::uint32_t>(period);
  const auto threshold = s.get<std::int64_t>("mmap_threshold_kb", defaults.mmap_threshold_kb);
  s.inRange<std::int64_t>("mmap_threshold_kb", threshold, 0, 1024 * 1024);
  o.mmap_threshold_kb = static_cast<std::uint32_t>(threshold);
  const auto release = s.get<std::int64_t>("heap_release_period_ms", defaults.heap_release_period_ms);
  s.inRange<std::int64_t>("heap_release_period_ms", release, 0, 3'600'000);
  o.heap_release_period_ms = static_cast<std::uint32_t>(release);
  const auto keep = s.get<std::int64_t>("heap_keep_mb", defaults.heap_keep_mb);
  s.inRange<std::int64_t>("heap_keep_mb", keep, 0, 1024);
  o.heap_keep_mb = static_cast<std::uint32_t>(keep);
  s.rejectUnknown();
  return o;
}

}  // namespace

CommonOptions parseCommonOptions(const std::string& yaml_text, const std::string& source) {
  return readCommonOptions(yaml::parseYaml(yaml_text, source), source);
}

CommonOptions loadCommonOptions(const std::string& path) {
  return readCommonOptions(yaml::loadYamlFile(path, "services configuration"), path);
}

CommonOptions resolveCommonOptions(const CommonCli& cli) {
  CommonOptions o = loadCommonOptions(cli.config_file.empty() ? configPath("services.yaml") : cli.config_file);
  if (!cli.sensor_id.empty()) o.sensor_id = cli.sensor_id;
  // The environment sits between the YAML and the flag: a container sets it for every service.
  if (const char* env = std::getenv("PLS4D_STATE_DIR"); env != nullptr && *env != '\0') o.state_dir = env;
  if (!cli.state_dir.empty()) o.state_dir = cli.state_dir;
  if (cli.domain >= 0) o.domain = static_cast<std::uint32_t>(cli.domain);
  if (!cli.log_level.empty()) {
    parseLogLevel(cli.log_level, "--log-level");
    o.log_level = cli.log_level;
  }
  return o;
}

}  // namespace pls4d::service
