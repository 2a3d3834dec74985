#pragma once
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "pls4d/core/label_config.hpp"
#include "pls4d/tracking/tracker_input.hpp"
#include "state_stream.hpp"

namespace pls4d::tracking::detail {

// Throws kInvalidArgument naming the missing field.
void validateInput(const TrackerInput& input, bool need_xyz);

// Ids 1..65535 (the 16 instance bits of a label); after the last it wraps, skipping ids in use.
class IdAllocator {
 public:
  explicit IdAllocator(std::uint32_t first = 1) : first_(first), next_(first) {}
  std::uint32_t next(const std::function<bool(std::uint32_t)>& in_use);
  void save(StateWriter& w) const { w.put(next_); }
  void restore(StateReader& r);

 private:
  std::uint32_t first_;
  std::uint32_t next_;
};

// Detects a new sequence (returns true: caller resets) and rejects frames that do not increase.
class SequenceGuard {
 public:
  bool startsNewSequence(const TrackerInput& input);
  void save(StateWriter& w) const;
  void restore(StateReader& r);

 private:
  bool started_ = false;
  SequenceId sequence_;
  FrameIndex last_frame_ = 0;
};

// learning class -> raw id, 256 entries; kNoRaw where the label config has no such class.
constexpr std::uint32_t kNoRaw = 0xFFFFFFFFu;
std::vector<std::uint32_t> rawLut(const LabelConfig& labels);

// Fills result.label from result.track_id: raw semantic id, instance = track id for thing points
// of instances with at least min_output_points points in their scan, else 0.
void writeLabels(const TrackerInput& input, const std::vector<std::uint32_t>& raw_lut, int min_output_points,
                 TrackResult& result);

}  // namespace pls4d::tracking::detail
