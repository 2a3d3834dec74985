#include "pls4d/pipeline/ground_truth_buffer.hpp"

#include <string>

#include "pls4d/core/error.hpp"

namespace pls4d::pipeline {

void GroundTruthBuffer::add(const SequenceId& sequence, FrameIndex frame, std::vector<std::uint32_t> labels) {
  if (sequence != sequence_) labels_.clear();
  sequence_ = sequence;
  labels_[frame] = std::move(labels);
}

bool GroundTruthBuffer::fill(const SequenceId& sequence, volume::Volume& volume) const {
  if (sequence != sequence_) return false;
  std::vector<std::uint32_t> filled(volume.size());
  for (std::size_t i = 0; i < volume.size(); ++i) {
    const auto it = labels_.find(volume.source_frame[i]);
    if (it == labels_.end()) return false;
    if (volume.source_index[i] >= it->second.size()) {
      throw Error(ErrorCode::kMismatch, "ground_truth frame " + std::to_string(volume.source_frame[i]),
                  "fewer labels than the volume's source index " + std::to_string(volume.source_index[i]));
    }
    filled[i] = it->second[volume.source_index[i]];
  }
  volume.labels = std::move(filled);
  return true;
}

void GroundTruthBuffer::forgetBefore(FrameIndex frame, FrameIndex keep) {
  while (!labels_.empty() && labels_.begin()->first + keep < frame) labels_.erase(labels_.begin());
}

}  // namespace pls4d::pipeline
