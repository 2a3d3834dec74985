#pragma once
#include <array>

#include <Eigen/Geometry>

namespace pls4d {

// A rigid transform, sensor to world unless a name says otherwise. Double precision: world
// coordinates of a long drive lose centimetres in float32.
using Pose = Eigen::Isometry3d;

// KITTI stores poses as the first three rows of a 4x4 matrix, row-major.
inline Pose poseFromRowMajor3x4(const std::array<double, 12>& m) {
  Eigen::Matrix4d h = Eigen::Matrix4d::Identity();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) h(r, c) = m[static_cast<std::size_t>(r * 4 + c)];
  Pose pose;
  pose.matrix() = h;
  return pose;
}

inline std::array<double, 12> poseToRowMajor3x4(const Pose& pose) {
  std::array<double, 12> m{};
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) m[static_cast<std::size_t>(r * 4 + c)] = pose.matrix()(r, c);
  return m;
}

}  // namespace pls4d
