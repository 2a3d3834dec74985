#include "pls4d/alignment/aligner.hpp"

#include <spdlog/spdlog.h>

#include "pls4d/alignment/pose_check.hpp"
#include "pls4d/alignment/transform_scan.hpp"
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

const Eigen::Vector3d& Aligner::locate(const FrameId& id, const Pose& sensor_to_world) {
  checkRigidPose(sensor_to_world, frameWhere(id) + ": pose", options_.rotation_tolerance);
  if (!origin_ || origin_sequence_ != id.sequence) {
    if (origin_) spdlog::debug("Aligner: sequence {} starts a new origin", id.sequence);
    origin_ = sensor_to_world.translation();
    origin_sequence_ = id.sequence;
  }
  return *origin_;
}

AlignedScan Aligner::align(const FrameId& id, const PointCloud& sensor_points, const Pose& sensor_to_world,
                           double stamp) {
  const Eigen::Vector3d origin = locate(id, sensor_to_world);
  AlignedScan out = transformScan(id, sensor_points, sensor_to_world, origin, stamp, options_);
  if (out.invalid_points > 0) {
    spdlog::warn("{}: {} of {} points outside the validity range [{}, {}] m from the sensor: dropped (label 0)",
                 frameWhere(id), out.invalid_points, out.size(), options_.min_range, options_.max_range);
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
