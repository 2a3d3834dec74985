#include "pls4d/alignment/aligner.hpp"

#include <limits>

#include <spdlog/spdlog.h>

#include "pls4d/alignment/pose_check.hpp"
#include "pls4d/core/error.hpp"

namespace pls4d::alignment {
namespace {

std::string frameWhere(const FrameId& id) {
  return "sequence " + id.sequence + " frame " + std::to_string(id.frame);
}

}  // namespace

Aligner::Aligner(AlignmentOptions options) : options_(options) {}

const Eigen::Vector3d& Aligner::origin() const {
  if (!origin_) throw Error(ErrorCode::kInvalidArgument, "Aligner", "no origin before the first scan");
  return *origin_;
}

void Aligner::restoreOrigin(const SequenceId& sequence, const Eigen::Vector3d& origin) {
  if (!origin.allFinite()) throw Error(ErrorCode::kInvalidArgument, "Aligner", "origin is not finite");
  origin_ = origin;
  origin_sequence_ = sequence;
}

void Aligner::reset() {
  origin_.reset();
  origin_sequence_.clear();
}

AlignedScan Aligner::align(const FrameId& id, const PointCloud& sensor_points, const Pose& sensor_to_world,
                           double stamp) {
  checkRigidPose(sensor_to_world, frameWhere(id) + ": pose", options_.rotation_tolerance);
  if (!origin_ || origin_sequence_ != id.sequence) {
    if (origin_) spdlog::debug("Aligner: sequence {} starts a new origin", id.sequence);
    origin_ = sensor_to_world.translation();
    origin_sequence_ = id.sequence;
  }

  AlignedScan out;
  out.id = id;
  out.pose = sensor_to_world;
  out.origin = *origin_;
  out.stamp = stamp;
  out.pose_in_origin = sensor_to_world;
  // Subtracting the origin from the translation in double first is what keeps float32 exact:
  // the rounded coordinates are then at most a window's extent from zero.
  out.pose_in_origin.translation() = sensor_to_world.translation() - *origin_;

  const Eigen::Matrix3d r = out.pose_in_origin.linear();
  const Eigen::Vector3d t = out.pose_in_origin.translation();
  const std::size_t n = sensor_points.size();
  out.world_points = PointCloud(n);
  const float* in = sensor_points.data();
  float* dst = out.world_points.data();
  const double min2 = options_.min_range * options_.min_range, max2 = options_.max_range * options_.max_range;
  constexpr float kNoPosition = std::numeric_limits<float>::quiet_NaN();
  for (std::size_t i = 0; i < n; ++i) {
    const float* p = in + i * PointCloud::kStride;
    const double r2 = double(p[0]) * p[0] + double(p[1]) * p[1] + double(p[2]) * p[2];
    if (!(r2 >= min2 && r2 <= max2)) {  // also false for NaN: nothing outside is ever transformed
      float* q = dst + i * PointCloud::kStride;
      q[0] = q[1] = q[2] = kNoPosition;
      q[3] = p[3];
      ++out.invalid_points;
      continue;
    }
    const Eigen::Vector3d w = r * Eigen::Vector3d(p[0], p[1], p[2]) + t;
    float* q = dst + i * PointCloud::kStride;
    q[0] = static_cast<float>(w.x());
    q[1] = static_cast<float>(w.y());
    q[2] = static_cast<float>(w.z());
    q[3] = p[3];
  }
  if (sensor_points.hasTime()) out.world_points.time() = sensor_points.time();
  if (out.invalid_points > 0) {
    spdlog::warn("{}: {} of {} points outside the validity range [{}, {}] m from the sensor: dropped (label 0)",
                 frameWhere(id), out.invalid_points, n, options_.min_range, options_.max_range);
  }
  return out;
}

AlignedScan Aligner::align(const FrameId& id, const PointCloud& sensor_points, const PoseTable& poses,
                           double stamp) {
  return align(id, sensor_points, poses.at(id.frame), stamp);
}

AlignedScan Aligner::align(const FrameId& id, const PointCloud& sensor_points, const std::optional<Pose>& pose,
                           double stamp) {
  if (!pose) throw Error(ErrorCode::kMismatch, frameWhere(id), "scan arrived without a pose");
  return align(id, sensor_points, *pose, stamp);
}

}  // namespace pls4d::alignment
