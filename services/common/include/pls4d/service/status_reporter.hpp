#pragma once
// StatusReporter: a worker's health on pls4d/status (transport::ServiceStatus): its state,
// the frames it finished and dropped, the last error, and since when it has been busy. A thread
// of its own publishes it on every change and every period, so a worker stuck inside one frame
// still reports (busy or waiting since ...), and the topic's liveliness QoS turns a dead worker's status
// not-alive at every reader. `pls4d status` reads it.
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>

#include "pls4d/transport/messages.hpp"
#include "pls4d/transport/writer.hpp"

namespace pls4d::service {

class ServiceNode;

class StatusReporter {
 public:
  // Publishes "starting" at once; period 0: only on changes.
  StatusReporter(transport::Writer<transport::ServiceStatus>& writer, std::string service, std::string sensor_id,
                 std::chrono::milliseconds period);
  // The writer of node's "status" topic, the period from the node's options.
  StatusReporter(ServiceNode& node, std::string service);
  // Publishes "stopping" and stops the thread.
  ~StatusReporter();
  StatusReporter(const StatusReporter&) = delete;
  StatusReporter& operator=(const StatusReporter&) = delete;

  void ready();
  // Working on a sample (SampleGuard calls these two around each one).
  void busy();
  void idle();
  // Holding a sample for another input (the sampler, for past predictions); since when it began.
  void waiting();
  // A frame finished (the last one is shown); published at once.
  void done(const std::string& sequence, std::uint32_t frame, std::int64_t sensor_stamp_ns);
  template <typename Header>
  void done(const Header& h) {
    done(h.sequence, h.frame, h.sensor_stamp_ns);
  }
  // A sample dropped as bad input: counted, its reason kept as the last error.
  void dropped(const std::string& error);
  // The status as it would be published now.
  transport::ServiceStatus snapshot() const;

 private:
  void publishLoop();

  transport::Writer<transport::ServiceStatus>& writer_;
  std::chrono::milliseconds period_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  transport::ServiceStatus status_;
  bool pending_ = true;  // a change not yet published
  bool stop_ = false;
  std::thread thread_;
};

}  // namespace pls4d::service
