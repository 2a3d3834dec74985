#pragma once
// ReplayWindow: how far a replay at pipeline pace (rate 0) may run ahead of the chain. At most
// max_in_flight frames are sent that no tracker of the sensor has finished yet, so no reader
// downstream fills up: a full reliable reader is what Cyclone 0.10 handles worst (its socket
// thread retries the sample and hears nothing else, or the sample is lost; services/README.md,
// "Replay at pipeline pace"). Time is passed in, so tests drive it without sleeping.
#include <chrono>
#include <cstddef>
#include <optional>
#include <string>

#include "pls4d/core/ids.hpp"

namespace pls4d::scan_ingest {

// What the trackers of this sensor report (their pls4d/status), read just before a send.
struct TrackerProgress {
  bool alive = false;                 // at least one tracker's status is alive
  std::optional<FrameIndex> finished;  // the newest frame of this sequence a tracker finished
};

class ReplayWindow {
 public:
  using Clock = std::chrono::steady_clock;
  // max_in_flight 0: no window. max_wait: how long to hold a frame while the trackers finish
  // nothing (the chain dropped the frames in flight, or its tracker is restarting) before it
  // goes anyway. first: the replay's first frame (a resumed replay's frames before it count
  // as done).
  ReplayWindow(std::size_t max_in_flight, std::chrono::milliseconds max_wait, FrameIndex first = 0);

  // Whether frame `next` may be sent now. Until a live tracker has been seen there is nothing
  // to pace on (ingest alone, or ingest and ego_align): it may. Once one has, a tracker that
  // is gone (killed, restarting) is no progress: the window holds, up to max_wait a frame.
  bool allows(FrameIndex next, const TrackerProgress& progress, Clock::time_point now);
  // Frames sent although the window was full, after max_wait without progress.
  std::size_t forced() const { return forced_; }

 private:
  std::size_t max_in_flight_;
  std::chrono::milliseconds max_wait_;
  FrameIndex first_;
  bool tracker_seen_ = false;
  std::optional<FrameIndex> finished_;
  std::optional<Clock::time_point> held_since_;
  std::size_t forced_ = 0;
};

}  // namespace pls4d::scan_ingest
