#pragma once
#include <string>
#include <vector>

#include "pls4d/core/ids.hpp"
#include "pls4d/core/pose.hpp"

namespace pls4d::alignment {

// The sensor-to-world poses of one sequence, indexed by frame (e.g. kitti::Sequence::poses()).
// Every pose is checked once at construction; asking for a frame that has none is an Error
// (kMismatch), never a silent identity.
class PoseTable {
 public:
  // `source` names the poses in errors (e.g. ".../poses.txt").
  PoseTable(std::vector<Pose> poses, std::string source, double rotation_tolerance);

  std::size_t size() const { return poses_.size(); }
  const Pose& at(FrameIndex frame) const;
  const std::string& source() const { return source_; }

 private:
  std::vector<Pose> poses_;
  std::string source_;
};

}  // namespace pls4d::alignment
