#pragma once
// FrameOrder: whether a frame's turn has come at a stage that needs its stream in order (the
// sampler's window, the tracker's tracks). A restarted service is sent the last samples of its
// transient_local input again, and Cyclone may hand its new reader a live sample before the
// last of that history, and the same sample twice (seen after a sampler's restart: 15, 18,
// 16, 17, 18; Cyclone's q_receive.c says as much of history for a reader that is not yet in
// sync). So a frame that skips ahead of the one expected next (the last + 1, or frame 0 of a new
// sequence or replay) waits a little for those before it, and one its stream has already passed
// is late. Time is passed in, for tests.
#include <chrono>
#include <optional>
#include <vector>

#include "pls4d/service/frame_log.hpp"

namespace pls4d::service {

enum class FrameTurn {
  kNow,   // the next frame of its stream, or a gap waited out or known not to fill
  kWait,  // frames before it may still come
  kLate,  // its stream is already past it (its sequence, an older stamp)
};

class FrameOrder {
 public:
  using Clock = std::chrono::steady_clock;
  // `gap_timeout`: how long a frame that skips ahead waits for the frames before it (0: never).
  // `last`: where the stream stood (a restarted service: its FrameLog's newest()).
  explicit FrameOrder(std::chrono::milliseconds gap_timeout, std::optional<LoggedFrame> last = std::nullopt);

  // The turn of `f`, which has waited `waited` at the head of the stage's queue. `window`, where
  // known and not empty (the frames its volume was built from), names the missing frames that
  // went down the chain at all: only those are waited for.
  FrameTurn turn(const LoggedFrame& f, Clock::duration waited, const std::vector<FrameIndex>* window = nullptr) const;
  // `f` went down the chain (processed or passed on): the stream is at `f`, unless `f` was late.
  void passed(const LoggedFrame& f);
  // Logs, once per frame, that `f` waits for the frames before it.
  void reportWait(const LoggedFrame& f);
  const std::optional<LoggedFrame>& last() const { return last_; }

 private:
  bool isLate(const LoggedFrame& f) const;
  FrameIndex expected(const LoggedFrame& f) const;  // the first frame `f` waits for
  std::chrono::milliseconds gap_timeout_;
  std::optional<LoggedFrame> last_;
  std::optional<LoggedFrame> wait_reported_;
};

// The order of a stage's queue: by sensor stamp, which grows with the frame within a replay and
// from one replay or sequence to the next.
template <typename Message>
bool stampedBefore(const Message& a, const Message& b) {
  return a.header.sensor_stamp_ns < b.header.sensor_stamp_ns;
}

}  // namespace pls4d::service
