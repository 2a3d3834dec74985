#pragma once
#include <optional>
#include <string>

#include "pls4d/alignment/aligned_scan.hpp"
#include "pls4d/alignment/alignment_options.hpp"
#include "pls4d/alignment/pose_table.hpp"

namespace pls4d::alignment {

// Moves scans of one sequence into a common frame. The first scan aligned fixes the origin at
// its pose's translation; a scan of another sequence starts a new origin. The transform is
// applied in double and only the origin-relative result is rounded to float32.
class Aligner {
 public:
  explicit Aligner(AlignmentOptions options = {});

  // Throws pls4d::Error (kFormat) naming the frame when the pose is not rigid or not finite.
  AlignedScan align(const FrameId& id, const PointCloud& sensor_points, const Pose& sensor_to_world,
                    double stamp);
  // As above with the pose looked up in `poses` (kMismatch when the frame has none).
  AlignedScan align(const FrameId& id, const PointCloud& sensor_points, const PoseTable& poses,
                    double stamp);
  // For poses that arrive with the scans: a missing pose is an Error (kMismatch), not identity.
  AlignedScan align(const FrameId& id, const PointCloud& sensor_points, const std::optional<Pose>& pose,
                    double stamp);

  // The origin of the common frame a scan with this pose goes into (fixed here by the first scan
  // of a sequence), without moving any point: what ego_align sends beside the pose. Throws as
  // align.
  const Eigen::Vector3d& locate(const FrameId& id, const Pose& sensor_to_world);
  const AlignmentOptions& options() const { return options_; }

  bool hasOrigin() const { return origin_.has_value(); }
  // World position of the current origin; throws kInvalidArgument before the first scan.
  const Eigen::Vector3d& origin() const;
  const SequenceId& originSequence() const { return origin_sequence_; }
  // Continues a sequence whose origin an earlier Aligner fixed (a service restarted mid-sequence
  // must keep the frame every scan it already published is in).
  void restoreOrigin(const SequenceId& sequence, const Eigen::Vector3d& origin);
  void reset();

 private:
  AlignmentOptions options_;
  std::optional<Eigen::Vector3d> origin_;
  SequenceId origin_sequence_;
};

}  // namespace pls4d::alignment
