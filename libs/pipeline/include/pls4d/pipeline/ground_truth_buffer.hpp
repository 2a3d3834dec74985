#pragma once
#include <cstdint>
#include <map>
#include <vector>

#include "pls4d/core/ids.hpp"
#include "pls4d/volume/volume.hpp"

namespace pls4d::pipeline {

// The inference service's ground truth for the oracle backend: the labels of the recent frames
// of one sequence, arriving on their own topic, and the labels of a volume's points filled from
// them (each point's source frame and index).
class GroundTruthBuffer {
 public:
  // The labels of (sequence, frame); a new sequence forgets the old one's.
  void add(const SequenceId& sequence, FrameIndex frame, std::vector<std::uint32_t> labels);
  // Fills volume.labels for a volume of `sequence`; false (labels untouched) while a source
  // frame's labels have not arrived. Throws pls4d::Error (kMismatch) naming the frame when its
  // labels are fewer than a source index.
  bool fill(const SequenceId& sequence, volume::Volume& volume) const;
  // Drops frames that no volume from `frame` on can use (they are more than `keep` frames old).
  void forgetBefore(FrameIndex frame, FrameIndex keep);
  std::size_t frames() const { return labels_.size(); }

 private:
  SequenceId sequence_;
  std::map<FrameIndex, std::vector<std::uint32_t>> labels_;
};

}  // namespace pls4d::pipeline
