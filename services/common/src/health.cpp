#include "pls4d/service/health.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <set>
#include <tuple>

namespace pls4d::service {
namespace {

constexpr const char* kPipelineOrder[] = {"scan_ingest", "ego_align", "volume_sampler", "inference",
                                          "tracker",     "metrics_sink", "public_output"};

// Position in the pipeline; services not in it sort last.
std::size_t rank(const std::string& service) {
  const auto* it = std::find(std::begin(kPipelineOrder), std::end(kPipelineOrder), service);
  return static_cast<std::size_t>(it - std::begin(kPipelineOrder));
}

std::string seconds(std::int64_t ns) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f s", static_cast<double>(ns) * 1e-9);
  return text;
}

}  // namespace

const char* toString(Health h) {
  switch (h) {
    case Health::kOk: return "ok";
    case Health::kStuck: return "stuck";
    case Health::kSilent: return "silent";
    case Health::kDead: return "dead";
    case Health::kStopped: return "stopped";
    case Health::kMissing: return "missing";
  }
  return "?";
}

std::vector<WorkerHealth> assessHealth(const std::vector<transport::InstanceSample<transport::ServiceStatus>>& seen,
                                       std::int64_t now_ns, const HealthOptions& options) {
  std::vector<WorkerHealth> out;
  std::set<std::pair<std::string, std::string>> present;  // (sensor, service)
  std::set<std::string> sensors;
  const auto stuck_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(options.stuck_after).count();
  const auto silent_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(options.silent_after).count();
  // A worker that died and was restarted (same sensor, service and host, started later) is
  // shown by its successor only.
  const auto replaced = [&](const transport::ServiceStatus& old) {
    return std::any_of(seen.begin(), seen.end(), [&](const auto& other) {
      const auto& n = other.message;
      return other.alive && n.header.sensor_id == old.header.sensor_id && n.service == old.service &&
             n.host == old.host && n.started_ns > old.started_ns;
    });
  };
  for (const auto& s : seen) {
    if (!s.alive && replaced(s.message)) continue;
    WorkerHealth w{s.message, Health::kOk, ""};
    const auto& st = w.status;
    sensors.insert(st.header.sensor_id);
    present.emplace(st.header.sensor_id, st.service);
    if (!s.alive) {
      const bool clean = st.state == "stopping";  // its last word (StatusReporter's destructor)
      w.health = clean ? Health::kStopped : Health::kDead;
      w.reason = clean ? "exited" : "no sign of life (liveliness lost): killed, crashed or frozen";
    } else if ((st.state == "busy" || st.state == "waiting") && st.busy_since_ns > 0 &&
               now_ns - st.busy_since_ns > stuck_ns) {
      w.health = Health::kStuck;
      w.reason = st.state + " for " + seconds(now_ns - st.busy_since_ns) + " after frame " +
                 std::to_string(st.header.frame);
    } else if (now_ns - st.stamp_ns > silent_ns) {
      w.health = Health::kSilent;
      w.reason = "last status " + seconds(now_ns - st.stamp_ns) + " ago";
    }
    out.push_back(std::move(w));
  }
  for (const auto& sensor : sensors) {
    for (const auto& service : options.expected) {
      if (present.count({sensor, service})) continue;
      WorkerHealth w;
      w.status.header.sensor_id = sensor;
      w.status.service = service;
      w.health = Health::kMissing;
      w.reason = "no worker of this sensor seen";
      out.push_back(std::move(w));
    }
  }
  std::sort(out.begin(), out.end(), [](const WorkerHealth& a, const WorkerHealth& b) {
    return std::make_tuple(a.status.header.sensor_id, rank(a.status.service), a.status.service, a.status.host,
                           a.status.pid) <
           std::make_tuple(b.status.header.sensor_id, rank(b.status.service), b.status.service, b.status.host,
                           b.status.pid);
  });
  return out;
}

}  // namespace pls4d::service
