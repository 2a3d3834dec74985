#pragma once
#include <Eigen/Core>

#include "pls4d/alignment/aligned_scan.hpp"
#include "pls4d/alignment/alignment_options.hpp"

namespace pls4d::alignment {

// Moves a scan into the common frame by a pose and origin already known: the Aligner's work
// after it has fixed the origin, and what a reader of a scan and its pose does (the services
// send the points once, on pls4d/raw_scan, and the pose beside them on pls4d/scan_pose). Points
// outside the validity range get NaN and are counted; nothing is logged. Checks nothing: the
// caller has checked the pose.
AlignedScan transformScan(const FrameId& id, const PointCloud& sensor_points, const Pose& sensor_to_world,
                          const Eigen::Vector3d& origin, double stamp, const AlignmentOptions& options);

// The sensor pose relative to the common frame's origin (AlignedScan::pose_in_origin): the origin
// subtracted from the translation in double, which is what keeps the float32 points exact.
Pose poseInOrigin(const Pose& sensor_to_world, const Eigen::Vector3d& origin);

// The scan's points left in the sensor frame, exactly as given, with NaN x, y, z where
// transformScan would drop them (outside the validity range); `invalid` counts those. What the
// public output sends: the .bin's values, not a round trip through float32 world coordinates.
PointCloud keepValidityRange(const PointCloud& sensor_points, const AlignmentOptions& options, std::size_t& invalid);

}  // namespace pls4d::alignment
