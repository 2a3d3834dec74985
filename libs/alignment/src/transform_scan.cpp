#include "pls4d/alignment/transform_scan.hpp"

#include <limits>

namespace pls4d::alignment {
namespace {

constexpr float kNoPosition = std::numeric_limits<float>::quiet_NaN();

// The validity range (squared distances from the sensor): false for NaN too, so nothing outside
// is ever used.
bool inRange(const float* p, double min2, double max2) {
  const double r2 = double(p[0]) * p[0] + double(p[1]) * p[1] + double(p[2]) * p[2];
  return r2 >= min2 && r2 <= max2;
}

}  // namespace

Pose poseInOrigin(const Pose& sensor_to_world, const Eigen::Vector3d& origin) {
  Pose p = sensor_to_world;
  p.translation() = sensor_to_world.translation() - origin;
  return p;
}

AlignedScan transformScan(const FrameId& id, const PointCloud& sensor_points, const Pose& sensor_to_world,
                          const Eigen::Vector3d& origin, double stamp, const AlignmentOptions& options) {
  AlignedScan out;
  out.id = id;
  out.pose = sensor_to_world;
  out.origin = origin;
  out.stamp = stamp;
  // The rounded coordinates are then at most a window's extent from zero.
  out.pose_in_origin = poseInOrigin(sensor_to_world, origin);

  const Eigen::Matrix3d r = out.pose_in_origin.linear();
  const Eigen::Vector3d t = out.pose_in_origin.translation();
  const std::size_t n = sensor_points.size();
  out.world_points = PointCloud(n);
  const float* in = sensor_points.data();
  float* dst = out.world_points.data();
  const double min2 = options.min_range * options.min_range, max2 = options.max_range * options.max_range;
  for (std::size_t i = 0; i < n; ++i) {
    const float* p = in + i * PointCloud::kStride;
    float* q = dst + i * PointCloud::kStride;
    q[3] = p[3];
    if (!inRange(p, min2, max2)) {
      q[0] = q[1] = q[2] = kNoPosition;
      ++out.invalid_points;
      continue;
    }
    const Eigen::Vector3d w = r * Eigen::Vector3d(p[0], p[1], p[2]) + t;
    q[0] = static_cast<float>(w.x());
    q[1] = static_cast<float>(w.y());
    q[2] = static_cast<float>(w.z());
  }
  if (sensor_points.hasTime()) out.world_points.time() = sensor_points.time();
  return out;
}

PointCloud keepValidityRange(const PointCloud& sensor_points, const AlignmentOptions& options, std::size_t& invalid) {
  PointCloud out = sensor_points;
  const double min2 = options.min_range * options.min_range, max2 = options.max_range * options.max_range;
  invalid = 0;
  float* p = out.data();
  for (std::size_t i = 0; i < out.size(); ++i, p += PointCloud::kStride) {
    if (inRange(p, min2, max2)) continue;
    p[0] = p[1] = p[2] = kNoPosition;
    ++invalid;
  }
  return out;
}

}  // namespace pls4d::alignment
