#include "synthetic_sequence.hpp"

#include <random>

#include "pls4d/core/ids.hpp"

namespace pls4d::kitti::testing {

SyntheticSequence writeSyntheticSequence(const std::filesystem::path& dir, std::size_t frames, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<std::size_t> count(50, 300);
  std::uniform_real_distribution<float> coord(-50.0f, 50.0f);
  std::uniform_real_distribution<double> angle(-0.5, 0.5);
  std::uniform_int_distribution<std::uint32_t> sem(0, 259), inst(0, 20);
  SyntheticSequence s;
  s.calib.velo_to_cam = Pose::Identity();
  s.calib.velo_to_cam.rotate(Eigen::AngleAxisd(angle(rng), Eigen::Vector3d::UnitZ()));
  s.calib.velo_to_cam.translation() = Eigen::Vector3d(0.1, -0.05, -0.3);
  s.calib.projections["P0"] = Eigen::Matrix<double, 3, 4>::Identity();
  for (std::size_t i = 0; i < frames; ++i) {
    PointCloud cloud;
    std::vector<std::uint32_t> labels;
    const std::size_t n = count(rng);
    for (std::size_t k = 0; k < n; ++k) {
      cloud.push_back(coord(rng), coord(rng), coord(rng), 0.5f);
      labels.push_back(encodeLabel(sem(rng), inst(rng)));
    }
    Pose pose = Pose::Identity();
    pose.rotate(Eigen::AngleAxisd(angle(rng), Eigen::Vector3d::UnitY()));
    pose.translation() = Eigen::Vector3d(0.0, 0.0, 1.2 * static_cast<double>(i));
    const std::string name = frameName(static_cast<std::uint32_t>(i));
    writeScan(dir / "velodyne" / (name + ".bin"), cloud);
    writeLabels(dir / "labels" / (name + ".label"), labels);
    s.scans.push_back(std::move(cloud));
    s.labels.push_back(std::move(labels));
    s.camera_poses.push_back(pose);
    s.times.push_back(0.1037 * static_cast<double>(i));
  }
  writePoses(dir / "poses.txt", s.camera_poses);
  writeTimes(dir / "times.txt", s.times);
  writeCalib(dir / "calib.txt", s.calib);
  return s;
}

}  // namespace pls4d::kitti::testing
