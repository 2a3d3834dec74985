#pragma once
#include <chrono>
#include <cstddef>
#include <optional>
#include <set>
#include <utility>

#include "pls4d/core/ids.hpp"

namespace pls4d::pipeline {

// The sampler service's wait for feedback: the volume of frame f samples its past scans
// f-1 .. f-tau+1 by the predictions made for them, which arrive from the tracker later. A
// frame is held until those predictions are in, or until it has waited `timeout`; then
// VolumeStage samples the past scans still without them by stand-ins. Time is passed in,
// so tests drive it without sleeping.
class FeedbackWait {
 public:
  // `stall_timeout` (>= timeout; default: timeout) replaces `timeout` while no prediction has
  // arrived for longer than `timeout`: the stages after the sampler are stopped (a crashed
  // service restarting), not merely slow, and holding costs only latency.
  FeedbackWait(FrameIndex tau, std::chrono::milliseconds timeout,
               std::optional<std::chrono::milliseconds> stall_timeout = std::nullopt);

  using Clock = std::chrono::steady_clock;
  // The predictions of (sequence, frame) arrived (at `now`, for the stall rule).
  void predictionArrived(const SequenceId& sequence, FrameIndex frame);
  void predictionArrived(const SequenceId& sequence, FrameIndex frame, Clock::time_point now);
  // The past scans of frame's window whose predictions are still awaited.
  std::size_t missing(const SequenceId& sequence, FrameIndex frame) const;
  // Hold the frame (it has waited `waited` so far)?
  bool holds(const SequenceId& sequence, FrameIndex frame, std::chrono::steady_clock::duration waited) const;
  // As above, with the stall rule: `now` tells how long no prediction has arrived.
  bool holds(const SequenceId& sequence, FrameIndex frame, Clock::duration waited, Clock::time_point now) const;
  // Whether the last prediction is older than the timeout (at `now`).
  bool stalled(Clock::time_point now) const;
  // The volume of (sequence, frame) was sent: its predictions are now awaited, unless they came
  // first (a restarted sampler is sent scans and feedback again in any order). A new sequence
  // forgets the old one's; frames that no later window reaches are forgotten.
  void volumeSent(const SequenceId& sequence, FrameIndex frame);

  std::chrono::milliseconds timeout() const { return timeout_; }

 private:
  FrameIndex tau_;
  std::chrono::milliseconds timeout_, stall_timeout_;
  std::optional<Clock::time_point> last_prediction_;
  SequenceId sequence_;
  std::set<FrameIndex> awaiting_;
  std::set<std::pair<SequenceId, FrameIndex>> early_;  // predictions that came before volumeSent
};

}  // namespace pls4d::pipeline
