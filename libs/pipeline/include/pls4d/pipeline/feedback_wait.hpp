#pragma once
#include <chrono>
#include <cstddef>
#include <set>

#include "pls4d/core/ids.hpp"

namespace pls4d::pipeline {

// The sampler service's wait for feedback: the volume of frame f samples its past scans
// f-1 .. f-tau+1 by the predictions made for them, which arrive from the tracker later. A
// frame is held until those predictions are in, or until it has waited `timeout`; then
// VolumeStage cuts the window at the newest past scan still without them. Time is passed in,
// so tests drive it without sleeping.
class FeedbackWait {
 public:
  FeedbackWait(FrameIndex tau, std::chrono::milliseconds timeout);

  // The predictions of (sequence, frame) arrived.
  void predictionArrived(const SequenceId& sequence, FrameIndex frame);
  // The past scans of frame's window whose predictions are still awaited.
  std::size_t missing(const SequenceId& sequence, FrameIndex frame) const;
  // Hold the frame (it has waited `waited` so far)?
  bool holds(const SequenceId& sequence, FrameIndex frame, std::chrono::steady_clock::duration waited) const;
  // The volume of (sequence, frame) was sent: its predictions are now awaited. A new sequence
  // forgets the old one's; frames that no later window reaches are forgotten.
  void volumeSent(const SequenceId& sequence, FrameIndex frame);

  std::chrono::milliseconds timeout() const { return timeout_; }

 private:
  FrameIndex tau_;
  std::chrono::milliseconds timeout_;
  SequenceId sequence_;
  std::set<FrameIndex> awaiting_;
};

}  // namespace pls4d::pipeline
