#pragma once
#include <cstdint>
#include <string>

#include <CLI/CLI.hpp>

namespace pls4d::service {

// Options every service shares; values in config/services.yaml (section `common`), each one
// overridable on the command line.
struct CommonOptions {
  std::string sensor_id = "lidar";  // message key and DDS partition this worker serves
  std::uint32_t domain = 0;         // DDS domain id
  std::string log_level = "info";   // trace | debug | info | warn | error | off
  bool publish_timing = true;       // publish a StageTiming per processed frame
  // Where the service keeps what it needs to resume after a crash (service::FrameLog); empty:
  // nothing kept, a restarted service starts afresh.
  std::string state_dir;
  // How often each worker publishes its status on pls4d/status (service::StatusReporter), besides
  // on every change; 0: on changes only.
  std::uint32_t status_period_ms = 1000;
  // service::HeapRelease: blocks this large or larger are mapped on their own (0: glibc's
  // dynamic threshold), and every heap_release_period_ms freed memory goes back (0: never).
  std::uint32_t mmap_threshold_kb = 0;
  std::uint32_t heap_release_period_ms = 1000;
  // Free heap glibc keeps between the releases instead of returning it at each free (0: its own
  // 128 kB), so that a scan's buffers do not page-fault in again every frame.
  std::uint32_t heap_keep_mb = 64;
};

// Command-line overrides; empty/unset fields keep the YAML value.
struct CommonCli {
  std::string config_file;  // default: configPath("services.yaml")
  std::string sensor_id;
  std::int64_t domain = -1;
  std::string log_level;
  std::string state_dir;
};

// --config, --sensor, --domain, --log-level, --state-dir.
void addCommonOptions(CLI::App& app, CommonCli& cli);

// Reads section `common` of a services YAML file. Error(kIo) for a missing file, Error(kConfig)
// naming "<file>: common.<field>" for unknown keys and bad values.
CommonOptions loadCommonOptions(const std::string& path);
CommonOptions parseCommonOptions(const std::string& yaml_text, const std::string& source);
// YAML (cli.config_file or the default) with the command-line overrides applied (and
// PLS4D_STATE_DIR, when set, for state_dir unless --state-dir is given).
CommonOptions resolveCommonOptions(const CommonCli& cli);

}  // namespace pls4d::service
