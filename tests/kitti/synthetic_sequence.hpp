#pragma once
// A small seeded SemanticKITTI sequence folder written with the library's own writers, for
// testing Sequence and Dataset without the real data.
#include <cstddef>
#include <filesystem>
#include <vector>

#include "pls4d/kitti/files.hpp"

namespace pls4d::kitti::testing {

struct SyntheticSequence {
  std::vector<PointCloud> scans;
  std::vector<std::vector<std::uint32_t>> labels;
  std::vector<Pose> camera_poses;
  std::vector<double> times;
  Calibration calib;
};

// Writes ROOT/sequences/<id>/{velodyne,labels,poses.txt,times.txt,calib.txt} with `frames`
// frames of random sizes, and returns what was written.
SyntheticSequence writeSyntheticSequence(const std::filesystem::path& sequence_dir, std::size_t frames,
                                         unsigned seed);

}  // namespace pls4d::kitti::testing
