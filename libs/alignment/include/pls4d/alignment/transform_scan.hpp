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

}  // namespace pls4d::alignment
