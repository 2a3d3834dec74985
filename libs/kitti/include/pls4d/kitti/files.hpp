#pragma once
// Readers and writers of the single SemanticKITTI files. Every reader throws pls4d::Error naming
// the file and the problem (never a crash, never silent garbage).
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/LU>

#include "pls4d/core/point_cloud.hpp"
#include "pls4d/core/pose.hpp"

namespace pls4d::kitti {

// What to do with a point whose x, y, z or remission is NaN or infinite.
enum class NonFinitePolicy {
  kReject,  // default: Error naming the file and the first bad point index
  kZero,    // keep the point (so label files stay aligned), set its values to 0 and report it
};

struct ScanReadOptions {
  NonFinitePolicy non_finite = NonFinitePolicy::kReject;
  // With kZero: receives the indices of the points that were zeroed.
  std::vector<std::uint32_t>* zeroed_points = nullptr;
};

// velodyne/NNNNNN.bin: float32 x, y, z, remission per point.
PointCloud readScan(const std::filesystem::path& file, const ScanReadOptions& options = {});
void writeScan(const std::filesystem::path& file, const PointCloud& cloud);

// labels/NNNNNN.label: uint32 per point. With expected_points, a different count is an Error.
std::vector<std::uint32_t> readLabels(const std::filesystem::path& file,
                                      std::optional<std::size_t> expected_points = std::nullopt);
void writeLabels(const std::filesystem::path& file, const std::vector<std::uint32_t>& labels);

// poses.txt: one 3x4 row-major matrix per line, camera-0 frame of frame 0.
std::vector<Pose> readPoses(const std::filesystem::path& file);
void writePoses(const std::filesystem::path& file, const std::vector<Pose>& poses);

// calib.txt: P0..P3 (3x4 camera projections) and Tr (velodyne to camera 0).
struct Calibration {
  std::map<std::string, Eigen::Matrix<double, 3, 4>> projections;  // "P0".."P3"
  Pose velo_to_cam = Pose::Identity();                             // Tr
};
Calibration readCalib(const std::filesystem::path& file);
void writeCalib(const std::filesystem::path& file, const Calibration& calib);

// times.txt: one timestamp in seconds per line.
std::vector<double> readTimes(const std::filesystem::path& file);
void writeTimes(const std::filesystem::path& file, const std::vector<double>& times);

// inv(Tr) as the reference code computes it (a general 4x4 inverse): KITTI's Tr rotation is
// orthonormal only to about 1e-7, so Isometry's transpose-inverse would differ slightly.
inline Pose inverseCalibration(const Pose& velo_to_cam) {
  Pose inverse;
  inverse.matrix() = velo_to_cam.matrix().inverse();
  return inverse;
}
// LiDAR pose of a frame in the world (camera-0 of frame 0) frame: inv(Tr) * P_i * Tr.
inline Pose lidarPose(const Pose& camera_pose, const Pose& velo_to_cam) {
  return inverseCalibration(velo_to_cam) * camera_pose * velo_to_cam;
}
// The inverse of lidarPose, for writing poses.txt from LiDAR poses.
inline Pose cameraPose(const Pose& lidar_pose, const Pose& velo_to_cam) {
  return velo_to_cam * lidar_pose * inverseCalibration(velo_to_cam);
}

// "NNNNNN" for a frame index.
std::string frameName(std::uint32_t frame);

}  // namespace pls4d::kitti
