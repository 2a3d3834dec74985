#pragma once
// StagePublisher: how a stage service publishes each result. A write waits for the topic's
// expected readers while fewer are matched: at the start (DDS discovery is asynchronous) and
// while a reader's service is down and restarting, so a crash downstream holds the stream
// instead of dropping it (what is written meanwhile is also kept for the late reader by the
// transient_local topics). Every result goes out with its StageTiming (when timing is
// published) and is counted for the service's closing log line.
#include <spdlog/spdlog.h>

#include <chrono>
#include <cstddef>

#include "pls4d/service/cpu_meter.hpp"
#include "pls4d/transport/messages.hpp"
#include "pls4d/transport/writer.hpp"

namespace pls4d::service {

template <typename Message>
class StagePublisher {
 public:
  StagePublisher(transport::Writer<Message>& out, transport::Writer<transport::StageTiming>& timings,
                 bool publish_timing, int readers, double wait_for_readers_s)
      : out_(out),
        timings_(timings),
        publish_timing_(publish_timing),
        readers_(readers),
        wait_(static_cast<long>(wait_for_readers_s * 1000.0)) {}

  // Writes msg, then its timing; payload_bytes (0 where the caller does not count them) feed
  // bytesPerFrame().
  void publish(const Message& msg, const transport::StageTiming& timing, std::size_t payload_bytes = 0) {
    write(msg, payload_bytes);
    if (publish_timing_) timings_.write(timing);
  }
  // A stage's second output, sent before the stage is done (its timing goes with the first).
  void publishUntimed(const Message& msg, std::size_t payload_bytes = 0) { write(msg, payload_bytes); }

  std::size_t frames() const { return frames_; }
  std::size_t bytesPerFrame() const { return frames_ ? bytes_ / frames_ : 0; }
  // The process's CPU per frame from the first write on (CpuMeter).
  double cpuMsPerFrame() const { return cpu_.msPerFrame(); }

 private:
  void write(const Message& msg, std::size_t payload_bytes) {
    // After a wait in vain, go on without waiting until the readers are all back (a reader that
    // never comes must not slow every write down).
    if (out_.matchedReaders() >= readers_) {
      gave_up_ = false;
    } else if (!gave_up_) {
      if (!first_) spdlog::warn("{}: a reader is gone; waiting up to {} ms for it", out_.topicName(), wait_.count());
      if (!out_.waitForReaders(readers_, wait_)) {
        spdlog::warn("fewer than {} reader(s) on {} after {} ms: publishing anyway", readers_, out_.topicName(),
                     wait_.count());
        gave_up_ = true;
      }
    }
    first_ = false;
    out_.write(msg);
    ++frames_;
    bytes_ += payload_bytes;
    cpu_.frame();
  }

  transport::Writer<Message>& out_;
  transport::Writer<transport::StageTiming>& timings_;
  bool publish_timing_;
  int readers_;
  std::chrono::milliseconds wait_;
  bool first_ = true;
  bool gave_up_ = false;
  std::size_t frames_ = 0, bytes_ = 0;
  CpuMeter cpu_;
};

}  // namespace pls4d::service
