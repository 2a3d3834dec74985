#include "pls4d/alignment/pose_table.hpp"

#include "pls4d/alignment/pose_check.hpp"
#include "pls4d/core/error.hpp"

namespace pls4d::alignment {

PoseTable::PoseTable(std::vector<Pose> poses, std::string source, double rotation_tolerance)
    : poses_(std::move(poses)), source_(std::move(source)) {
  for (std::size_t i = 0; i < poses_.size(); ++i) {
    checkRigidPose(poses_[i], source_ + ": pose of frame " + std::to_string(i), rotation_tolerance);
  }
}

const Pose& PoseTable::at(FrameIndex frame) const {
  if (frame >= poses_.size()) {
    throw Error(ErrorCode::kMismatch, source_,
                "no pose for frame " + std::to_string(frame) + " (" + std::to_string(poses_.size()) + " poses)");
  }
  return poses_[frame];
}

}  // namespace pls4d::alignment
