#include "pls4d/kitti/sequence.hpp"

#include <system_error>

#include "pls4d/core/error.hpp"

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

void preparePredictionRoot(const std::filesystem::path& root, bool overwrite) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(root, ec)) return;
  if (!fs::is_directory(root, ec)) throw Error(ErrorCode::kIo, root.string(), "not a folder");
  if (fs::is_empty(root, ec)) return;
  if (!overwrite) {
    throw Error(ErrorCode::kIo, root.string(),
                "not empty: an earlier run's predictions would mix with this run's; pass --overwrite to clear it "
                "first, or choose another --out");
  }
  for (const auto& entry : fs::directory_iterator(root)) {
    const std::string name = entry.path().filename().string();
    if (name != "sequences" && name != "metrics.json" && name != "metrics.txt") {
      throw Error(ErrorCode::kIo, entry.path().string(),
                  "--overwrite clears only a run's outputs (sequences/, metrics.json, metrics.txt); this is "
                  "something else: remove it yourself or choose another --out");
    }
  }
  fs::remove_all(root, ec);
  if (ec) throw Error(ErrorCode::kIo, root.string(), "cannot clear: " + ec.message());
}

}  // namespace pls4d::kitti
