#include "pls4d/pipeline/feedback_wait.hpp"

#include <algorithm>

namespace pls4d::pipeline {

FeedbackWait::FeedbackWait(FrameIndex tau, std::chrono::milliseconds timeout,
                           std::optional<std::chrono::milliseconds> stall_timeout)
    : tau_(tau), timeout_(timeout), stall_timeout_(std::max(timeout, stall_timeout.value_or(timeout))) {}

void FeedbackWait::predictionArrived(const SequenceId& sequence, FrameIndex frame, Clock::time_point now) {
  last_prediction_ = now;
  predictionArrived(sequence, frame);
}

bool FeedbackWait::stalled(Clock::time_point now) const {
  return last_prediction_ && now - *last_prediction_ > timeout_;
}

bool FeedbackWait::holds(const SequenceId& sequence, FrameIndex frame, Clock::duration waited,
                         Clock::time_point now) const {
  if (missing(sequence, frame) == 0) return false;
  return waited < (stalled(now) ? stall_timeout_ : timeout_);
}

void FeedbackWait::predictionArrived(const SequenceId& sequence, FrameIndex frame) {
  if (sequence == sequence_) awaiting_.erase(frame);
}

std::size_t FeedbackWait::missing(const SequenceId& sequence, FrameIndex frame) const {
  if (sequence != sequence_) return 0;
  std::size_t n = 0;
  for (FrameIndex a : awaiting_) n += (a < frame && frame - a < tau_) ? 1 : 0;
  return n;
}

bool FeedbackWait::holds(const SequenceId& sequence, FrameIndex frame,
                         std::chrono::steady_clock::duration waited) const {
  return missing(sequence, frame) > 0 && waited < timeout_;
}

void FeedbackWait::volumeSent(const SequenceId& sequence, FrameIndex frame) {
  if (sequence != sequence_) awaiting_.clear();
  sequence_ = sequence;
  awaiting_.insert(frame);
  while (!awaiting_.empty() && *awaiting_.begin() + tau_ <= frame) awaiting_.erase(awaiting_.begin());
}

}  // namespace pls4d::pipeline
