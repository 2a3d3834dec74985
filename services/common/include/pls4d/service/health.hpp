#pragma once
// Health of the running workers, judged from what pls4d/status holds (service::StatusReporter):
// what `pls4d status` prints. Pure, so that each verdict is tested without processes.
#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include "pls4d/transport/messages.hpp"
#include "pls4d/transport/reader.hpp"

namespace pls4d::service {

enum class Health {
  kOk,
  kStuck,    // alive, but busy with (or waiting for) one sample longer than stuck_after
  kSilent,   // alive, but its last status is older than silent_after
  kDead,     // its liveliness lease ran out: killed, crashed or frozen
  kStopped,  // it exited (and said so)
  kMissing,  // an expected service of a sensor that has others, never seen
};
const char* toString(Health h);

struct HealthOptions {
  std::chrono::milliseconds stuck_after{10000};
  std::chrono::milliseconds silent_after{10000};
  // Services every sensor's chain needs (public_output is optional: public_output.yaml).
  std::vector<std::string> expected = {"scan_ingest", "ego_align", "volume_sampler", "inference", "tracker",
                                       "metrics_sink"};
};

struct WorkerHealth {
  transport::ServiceStatus status;  // for kMissing only the sensor and the service are set
  Health health = Health::kOk;
  std::string reason;               // why it is not ok ("" when ok)
};

// One entry per worker seen, plus one per missing service; by sensor, then in pipeline order.
std::vector<WorkerHealth> assessHealth(const std::vector<transport::InstanceSample<transport::ServiceStatus>>& seen,
                                       std::int64_t now_ns, const HealthOptions& options);

}  // namespace pls4d::service
