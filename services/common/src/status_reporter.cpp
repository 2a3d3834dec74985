#include "pls4d/service/status_reporter.hpp"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <array>

#include "pls4d/core/error.hpp"
#include "pls4d/service/service_node.hpp"
#include "pls4d/service/stage_timer.hpp"

namespace pls4d::service {
namespace {

constexpr std::size_t kMaxError = 255;  // ServiceStatus.last_error is a string<256>
constexpr std::size_t kMaxHost = 64;

std::string hostName() {
  std::array<char, 256> name{};
  if (gethostname(name.data(), name.size() - 1) != 0) return "unknown";
  std::string host(name.data());
  if (host.size() > kMaxHost) host.resize(kMaxHost);
  return host.empty() ? "unknown" : host;
}

}  // namespace

StatusReporter::StatusReporter(transport::Writer<transport::ServiceStatus>& writer, std::string service,
                               std::string sensor_id, std::chrono::milliseconds period)
    : writer_(writer), period_(period) {
  status_.header.sensor_id = std::move(sensor_id);
  status_.service = std::move(service);
  status_.host = hostName();
  status_.pid = static_cast<std::uint32_t>(getpid());
  status_.state = "starting";
  status_.started_ns = nowNs();
  thread_ = std::thread([this] { publishLoop(); });
}

StatusReporter::StatusReporter(ServiceNode& node, std::string service)
    : StatusReporter(node.writer<transport::ServiceStatus>("status"), std::move(service), node.common().sensor_id,
                     std::chrono::milliseconds(node.common().status_period_ms)) {}

StatusReporter::~StatusReporter() {
  {
    std::lock_guard lock(mutex_);
    status_.state = "stopping";
    status_.busy_since_ns = 0;
    pending_ = true;
    stop_ = true;
  }
  wake_.notify_one();
  thread_.join();
}

void StatusReporter::ready() {
  std::lock_guard lock(mutex_);
  status_.state = "ready";
  pending_ = true;
  wake_.notify_one();
}

void StatusReporter::busy() {
  // Not published on its own: a frame that finishes before the next period never shows as busy;
  // one that does not shows with its start time.
  std::lock_guard lock(mutex_);
  status_.state = "busy";
  status_.busy_since_ns = nowNs();
}

void StatusReporter::waiting() {
  std::lock_guard lock(mutex_);
  if (status_.state == "waiting") return;  // since the first time
  status_.state = "waiting";
  status_.busy_since_ns = nowNs();
}

void StatusReporter::idle() {
  std::lock_guard lock(mutex_);
  status_.state = "ready";
  status_.busy_since_ns = 0;
}

void StatusReporter::done(const std::string& sequence, std::uint32_t frame, std::int64_t sensor_stamp_ns) {
  std::lock_guard lock(mutex_);
  ++status_.frames_processed;
  status_.header.sequence = sequence;
  status_.header.frame = frame;
  status_.header.sensor_stamp_ns = sensor_stamp_ns;
  // Published at once, not at the next period: scan_ingest's replay window paces on it.
  pending_ = true;
  wake_.notify_one();
}

void StatusReporter::dropped(const std::string& error) {
  std::lock_guard lock(mutex_);
  status_.state = "ready";
  status_.busy_since_ns = 0;
  ++status_.frames_dropped;
  status_.last_error = error.substr(0, kMaxError);
  pending_ = true;
  wake_.notify_one();
}

transport::ServiceStatus StatusReporter::snapshot() const {
  std::lock_guard lock(mutex_);
  auto s = status_;
  s.stamp_ns = nowNs();
  return s;
}

// Every write happens on this thread: the writer is not shared with the caller's thread.
void StatusReporter::publishLoop() {
  std::unique_lock lock(mutex_);
  while (true) {
    if (period_.count() > 0) {
      wake_.wait_for(lock, period_, [this] { return pending_ || stop_; });
    } else {
      wake_.wait(lock, [this] { return pending_ || stop_; });
    }
    status_.stamp_ns = nowNs();
    const auto status = status_;
    pending_ = false;
    const bool last = stop_;
    lock.unlock();
    try {
      writer_.write(status);
    } catch (const Error& e) {  // health must never take the worker down
      spdlog::warn("status not published: {}", e.what());
    }
    if (last) return;
    lock.lock();
  }
}

}  // namespace pls4d::service
