#pragma once
// FrameLog: the frames a service has finished, so that what a restarted service is sent again
// (the last samples the transient_local topics keep for a late reader) is not processed twice,
// and so that a service can resume where it stopped. A frame is (sequence, frame, sensor
// stamp): a new replay of a sequence has new stamps and is processed as new. With a state
// file the log survives the process: it is rewritten atomically after each frame, together
// with the service's own state (opaque bytes, e.g. the tracker's tracks), so both always agree.
#include <cstdint>
#include <deque>
#include <optional>
#include <string>

#include "pls4d/core/ids.hpp"

namespace pls4d::service {

struct LoggedFrame {
  SequenceId sequence;
  FrameIndex frame = 0;
  std::int64_t stamp_ns = 0;
  bool operator==(const LoggedFrame& o) const {
    return frame == o.frame && stamp_ns == o.stamp_ns && sequence == o.sequence;
  }
};

class FrameLog {
 public:
  static constexpr std::size_t kKept = 256;  // recent frames remembered (far more than any replay)

  // Empty `state_file`: in memory only. Otherwise the file is read when it exists; throws
  // pls4d::Error (kFormat) naming it when it is not a frame log.
  explicit FrameLog(std::string state_file = "");

  bool done(const LoggedFrame& f) const;
  // Records f (and the service state that includes it); with a state file, writes it first.
  // Throws pls4d::Error (kIo) naming the file when it cannot be written.
  void markDone(const LoggedFrame& f, std::string state = {});
  std::optional<LoggedFrame> last() const;
  // The frame with the newest stamp: where the stream stands (a late frame logged after it is
  // older), what a restarted service takes its next frame's turn from.
  std::optional<LoggedFrame> newest() const;
  // The service state saved with the last frame ("" when none).
  const std::string& state() const { return state_; }
  bool restored() const { return restored_; }
  std::size_t size() const { return frames_.size(); }

 private:
  std::string file_;
  std::deque<LoggedFrame> frames_;  // oldest first
  std::string state_;
  bool restored_ = false;
};

void logSkipped(const std::string& topic, const SequenceId& sequence, FrameIndex frame);

// The frame of a message header.
template <typename Header>
LoggedFrame frameOf(const Header& h) {
  return {h.sequence, h.frame, h.sensor_stamp_ns};
}

// Whether the sample with this header was processed before (a restarted service is sent the
// last ones again); says so in the log.
template <typename Header>
bool alreadyDone(const FrameLog& log, const Header& h, const std::string& topic) {
  if (!log.done(frameOf(h))) return false;
  logSkipped(topic, h.sequence, h.frame);
  return true;
}
// The state file of `service` for `sensor` in `state_dir` ("" when state_dir is empty).
std::string stateFile(const std::string& state_dir, const std::string& service, const std::string& sensor);

}  // namespace pls4d::service
