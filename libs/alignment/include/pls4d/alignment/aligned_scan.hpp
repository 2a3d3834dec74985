#pragma once
#include <cmath>
#include <vector>

#include <Eigen/Core>

#include "pls4d/core/ids.hpp"
#include "pls4d/core/point_cloud.hpp"
#include "pls4d/core/pose.hpp"

namespace pls4d::alignment {

// One scan moved into the sequence's common frame (paper Sec. 3.1). Coordinates are relative to
// the sequence origin (the translation of its first pose) so float32 keeps sub-millimetre
// precision wherever the absolute world frame is (UTM, 10 km into a drive, ...).
struct AlignedScan {
  FrameId id;
  // x, y, z in origin-relative world coordinates (axes of the world frame), remission kept;
  // point i is raw point i of the scan (same order, same count). A point outside the validity
  // range (AlignmentOptions) has NaN x, y, z: it has no position and takes part in nothing.
  PointCloud world_points;
  Pose pose = Pose::Identity();               // sensor to absolute world, as given
  Pose pose_in_origin = Pose::Identity();     // sensor to origin-relative world
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  // world position of the origin
  double stamp = 0.0;                         // seconds
  std::size_t invalid_points = 0;             // points dropped by the validity range

  std::size_t size() const { return world_points.size(); }
  // Whether point i has a position (is inside the validity range).
  bool valid(std::size_t i) const { return !std::isnan(world_points.data()[i * PointCloud::kStride]); }
  // Sensor position in origin-relative coordinates (centre of the volume's radius filter).
  Eigen::Vector3d sensorPosition() const { return pose_in_origin.translation(); }
};

}  // namespace pls4d::alignment
