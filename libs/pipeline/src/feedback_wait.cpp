#include "pls4d/pipeline/feedback_wait.hpp"

#include <algorithm>
#include <iterator>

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
  // Before its volume was (re)counted as sent: a restarted sampler is sent the feedback of the
  // frames it had sent and their scans again, in any order.
  if (sequence != sequence_ || awaiting_.erase(frame) == 0) early_.insert({sequence, frame});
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
  if (early_.erase({sequence, frame}) == 0) awaiting_.insert(frame);
  while (!awaiting_.empty() && *awaiting_.begin() + tau_ <= frame) awaiting_.erase(awaiting_.begin());
  // Early arrivals no later window reaches, and those of other sequences, are forgotten.
  for (auto it = early_.begin(); it != early_.end();) {
    it = (it->first != sequence || it->second + tau_ <= frame) ? early_.erase(it) : std::next(it);
  }
}

}  // namespace pls4d::pipeline
