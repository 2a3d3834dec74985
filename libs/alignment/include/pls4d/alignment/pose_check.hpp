#pragma once
#include <string>

#include "pls4d/core/pose.hpp"

namespace pls4d::alignment {

// Throws pls4d::Error (kFormat) naming `where` when a pose is not a rigid transform: a
// non-finite entry, a rotation that is not orthonormal or has det != +1 (within `tolerance`),
// or a last row other than [0 0 0 1]. Never repairs a pose silently.
void checkRigidPose(const Pose& pose, const std::string& where, double tolerance);

}  // namespace pls4d::alignment
