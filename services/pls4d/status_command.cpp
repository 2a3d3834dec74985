// pls4d status: the running pls4d workers of a DDS domain and their health, from pls4d/status
// (each service's StatusReporter), so that an operator sees a dead, stuck or missing stage at once.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include "commands.hpp"
#include "pls4d/core/atomic_file.hpp"
#include "pls4d/core/error.hpp"
#include "pls4d/service/health.hpp"
#include "pls4d/service/options.hpp"
#include "pls4d/service/service_node.hpp"
#include "pls4d/service/shutdown.hpp"
#include "pls4d/service/stage_timer.hpp"

namespace pls4d::cli {
namespace {

struct StatusArgs {
  service::CommonCli common;
  double wait_s = 2.0;
  double stuck_after_s = 10.0;
  double silent_after_s = 10.0;
  std::vector<std::string> expect;
  std::string json;
  bool watch = false;
};

std::string ago(std::int64_t now_ns, std::int64_t then_ns) {
  if (then_ns <= 0) return "-";
  char text[32];
  std::snprintf(text, sizeof text, "%.1fs", static_cast<double>(now_ns - then_ns) * 1e-9);
  return text;
}

std::string table(const std::vector<service::WorkerHealth>& workers, std::int64_t now_ns) {
  std::ostringstream out;
  char line[512];
  std::snprintf(line, sizeof line, "%-10s %-15s %-12s %7s %-9s %7s %7s %-12s %8s %-8s %s\n", "sensor", "service",
                "host", "pid", "state", "frames", "dropped", "last frame", "up", "health", "why / last error");
  out << line;
  for (const auto& w : workers) {
    const auto& s = w.status;
    const bool seen = w.health != service::Health::kMissing;
    const std::string last =
        seen && !s.header.sequence.empty() ? s.header.sequence + "/" + std::to_string(s.header.frame) : "-";
    std::snprintf(line, sizeof line, "%-10s %-15s %-12s %7s %-9s %7s %7s %-12s %8s %-8s %s\n",
                  s.header.sensor_id.c_str(), s.service.c_str(), seen ? s.host.c_str() : "-",
                  seen ? std::to_string(s.pid).c_str() : "-", seen ? s.state.c_str() : "-",
                  seen ? std::to_string(s.frames_processed).c_str() : "-",
                  seen ? std::to_string(s.frames_dropped).c_str() : "-", last.c_str(),
                  seen ? ago(now_ns, s.started_ns).c_str() : "-", service::toString(w.health),
                  (!w.reason.empty() ? w.reason : s.last_error).c_str());
    out << line;
  }
  return out.str();
}

nlohmann::json toJson(const std::vector<service::WorkerHealth>& workers, std::int64_t now_ns) {
  nlohmann::json list = nlohmann::json::array();
  bool healthy = true;
  for (const auto& w : workers) {
    const auto& s = w.status;
    healthy = healthy && w.health == service::Health::kOk;
    list.push_back({{"sensor", s.header.sensor_id},
                    {"service", s.service},
                    {"host", s.host},
                    {"pid", s.pid},
                    {"state", s.state},
                    {"frames_processed", s.frames_processed},
                    {"frames_dropped", s.frames_dropped},
                    {"last_sequence", s.header.sequence},
                    {"last_frame", s.header.frame},
                    {"started_ns", s.started_ns},
                    {"status_stamp_ns", s.stamp_ns},
                    {"busy_since_ns", s.busy_since_ns},
                    {"last_error", s.last_error},
                    {"health", service::toString(w.health)},
                    {"reason", w.reason}});
  }
  return {{"now_ns", now_ns}, {"healthy", healthy && !workers.empty()}, {"workers", list}};
}

int runStatus(const StatusArgs& args) {
  service::ShutdownWatcher shutdown;  // Ctrl-C ends --watch
  // The reader only listens: no heap policy, no status of its own.
  service::CommonOptions common = service::resolveCommonOptions(args.common);
  common.heap_release_period_ms = 0;
  common.mmap_threshold_kb = 0;
  common.log_level = "warn";
  service::ServiceNode node(common);
  auto& reader = node.reader<transport::ServiceStatus>("status");
  service::HealthOptions options;
  options.stuck_after = std::chrono::milliseconds(static_cast<long>(args.stuck_after_s * 1000));
  options.silent_after = std::chrono::milliseconds(static_cast<long>(args.silent_after_s * 1000));
  if (!args.expect.empty()) options.expected = args.expect;
  // Discovery, then the workers' transient-local statuses, take a moment to arrive.
  const auto settle = std::chrono::steady_clock::now() + std::chrono::milliseconds(static_cast<long>(args.wait_s * 1000));
  while (std::chrono::steady_clock::now() < settle && !shutdown.requested())
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  while (true) {
    const auto now = service::nowNs();
    auto seen = reader.readInstances();
    if (!args.common.sensor_id.empty()) {  // --sensor: that sensor's workers only
      seen.erase(std::remove_if(seen.begin(), seen.end(),
                                [&](const auto& s) { return s.message.header.sensor_id != args.common.sensor_id; }),
                 seen.end());
    }
    const auto workers = service::assessHealth(seen, now, options);
    const auto json = toJson(workers, now);
    if (workers.empty()) {
      std::cout << "no pls4d worker on domain " << common.domain << " (waited " << args.wait_s << " s)\n";
    } else {
      std::cout << table(workers, now);
    }
    std::cout.flush();
    if (!args.json.empty()) {
      if (args.json == "-") std::cout << json.dump(2) << "\n";
      else writeFileAtomically(args.json, json.dump(2) + "\n");
    }
    if (!args.watch || shutdown.requested()) return json["healthy"].get<bool>() ? 0 : 1;
    for (int i = 0; i < 20 && !shutdown.requested(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(50));
    if (shutdown.requested()) return json["healthy"].get<bool>() ? 0 : 1;
    std::cout << "\n";
  }
}

}  // namespace

Command addStatusCommand(CLI::App& parent) {
  auto args = std::make_shared<StatusArgs>();
  CLI::App* app = parent.add_subcommand(
      "status", "List the running pls4d services of a DDS domain with their health (exit 1 unless all are ok)");
  app->add_option("--config", args->common.config_file, "services YAML: the domain (default: config/services.yaml)");
  app->add_option("--domain", args->common.domain, "DDS domain id")->check(CLI::Range(0, 232));
  app->add_option("--sensor", args->common.sensor_id, "only this sensor's workers");
  app->add_option("--wait", args->wait_s, "seconds to listen before the first listing (discovery)")
      ->check(CLI::Range(0.0, 600.0))
      ->capture_default_str();
  app->add_option("--stuck-after", args->stuck_after_s, "a worker busy or waiting this many seconds is stuck")
      ->check(CLI::Range(0.1, 86400.0))
      ->capture_default_str();
  app->add_option("--silent-after", args->silent_after_s,
                  "a worker whose last status is this many seconds old is silent")
      ->check(CLI::Range(0.1, 86400.0))
      ->capture_default_str();
  app->add_option("--expect", args->expect,
                  "services every sensor needs (default: the six pipeline stages; public_output is optional)");
  app->add_option("--json", args->json, "also write the listing as JSON to this file (- for stdout)");
  app->add_flag("--watch", args->watch, "list again every second until Ctrl-C");
  return {app, [args] { return runStatus(*args); }};
}

}  // namespace pls4d::cli
