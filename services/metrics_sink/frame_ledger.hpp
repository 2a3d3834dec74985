#pragma once
#include <chrono>
#include <cstddef>
#include <map>
#include <set>
#include <vector>

#include "frame_set.hpp"
#include "pls4d/core/ids.hpp"

namespace pls4d::metrics_sink {

// Which frames of each sequence the sink has received, and which it gives up as lost. The
// pipeline's topics are reliable and in order, so a frame still missing after a later frame of
// its sequence arrived was dropped on the way (a stage rejected it, a service died); after
// `lost_after` it is declared lost, by number. Time is passed in, so tests need no sleeping.
class FrameLedger {
 public:
  using Clock = std::chrono::steady_clock;
  explicit FrameLedger(std::chrono::milliseconds lost_after) : lost_after_(lost_after) {}

  // A frame arrived (a frame declared lost that arrives after all is no longer lost).
  void received(const SequenceId& sequence, FrameIndex frame, Clock::time_point now);
  // Frames that became lost by `now`, each reported once, in order.
  std::vector<FrameId> declareLost(Clock::time_point now);
  // With `expected` frames in all: whether the ones not yet seen are to be given up (nothing
  // arrived for `lost_after`); then they are counted in lostCount() (they have no number).
  bool giveUpTail(std::size_t expected, Clock::time_point now);

  // A received frame that could not be scored (its ground truth or prediction was rejected).
  void unscored(const SequenceId& sequence, FrameIndex frame) { sequences_[sequence].unscored.insert(frame); }

  // Lost frames of `sequence`, ascending; notScored adds the unscored ones (for the report).
  std::vector<FrameIndex> lost(const SequenceId& sequence) const;
  std::vector<FrameIndex> notScored(const SequenceId& sequence) const;
  std::size_t receivedCount() const { return received_; }
  std::size_t lostCount() const;
  std::size_t unscoredCount() const;
  // Frames given up by giveUpTail (after the last one received; their numbers are unknown).
  std::size_t tailLost() const { return tail_lost_; }

 private:
  struct Sequence {
    FrameSet seen;
    std::map<FrameIndex, Clock::time_point> missing;  // frame -> when a later frame showed it missing
    std::set<FrameIndex> lost;
    std::set<FrameIndex> unscored;
  };
  std::chrono::milliseconds lost_after_;
  std::map<SequenceId, Sequence> sequences_;
  std::size_t received_ = 0, tail_lost_ = 0;
  Clock::time_point last_arrival_{};
};

}  // namespace pls4d::metrics_sink
