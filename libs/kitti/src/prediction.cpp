#include "pls4d/kitti/sequence.hpp"

namespace pls4d::kitti {

std::filesystem::path predictionPath(const std::filesystem::path& root, const SequenceId& sequence,
                                     FrameIndex frame) {
  return root / "sequences" / sequence / "predictions" / (frameName(frame) + ".label");
}

void writePrediction(const std::filesystem::path& root, const SequenceId& sequence, FrameIndex frame,
                     const std::vector<std::uint32_t>& labels) {
  writeLabels(predictionPath(root, sequence, frame), labels);  // creates the folders
}

std::vector<std::uint32_t> readPrediction(const std::filesystem::path& root, const SequenceId& sequence,
                                          FrameIndex frame, std::size_t expected_points) {
  return readLabels(predictionPath(root, sequence, frame), expected_points);
}

}  // namespace pls4d::kitti
