#pragma once
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "pls4d/core/ids.hpp"

namespace pls4d::tracking {

// One processed 4D volume, borrowed: per volume point its source scan and index in that scan
// (which identifies the point across overlapping volumes), the clustering's local instance id and
// the predicted learning class. xyz (N x 3, world) is only needed by the Kalman tracker.
struct TrackerInput {
  SequenceId sequence;
  FrameIndex current_frame = 0;
  std::size_t num_points = 0;
  const FrameIndex* source_frame = nullptr;
  const std::uint32_t* source_index = nullptr;
  const std::uint32_t* instance = nullptr;  // local to the volume, 0 = none
  const std::uint8_t* semantic = nullptr;   // learning class (things 1..8)
  const float* xyz = nullptr;
};

struct TrackResult {
  // Per volume point: persistent track id (0 = none), before the output size filter.
  std::vector<std::uint32_t> track_id;
  // Per volume point: encodeLabel(raw semantic, track id), with stuff points and instances under
  // min_output_points points in that point's scan written as instance 0.
  std::vector<std::uint32_t> label;
  // (local instance id, track id) for every local instance that got a track.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> assignment;
};

// Labels of one scan of the volume (current or past), indexed by source point index; points of
// that scan the volume does not hold get `fill` (the pipeline fills them by nearest neighbour).
// Throws pls4d::Error(kInvalidArgument) when a source index is >= scan_size.
std::vector<std::uint32_t> scanLabels(const TrackerInput& input, const TrackResult& result, FrameIndex frame,
                                      std::size_t scan_size, std::uint32_t fill = 0);

}  // namespace pls4d::tracking
