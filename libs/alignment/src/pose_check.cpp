#include "pls4d/alignment/pose_check.hpp"

#include <cmath>
#include <sstream>

#include "pls4d/core/error.hpp"

namespace pls4d::alignment {

void checkRigidPose(const Pose& pose, const std::string& where, double tolerance) {
  const Eigen::Matrix4d& m = pose.matrix();
  if (!m.allFinite()) throw Error(ErrorCode::kFormat, where, "pose has a non-finite entry");
  const Eigen::RowVector4d last(0, 0, 0, 1);
  if ((m.row(3) - last).cwiseAbs().maxCoeff() > tolerance) {
    throw Error(ErrorCode::kFormat, where, "pose's last row is not [0 0 0 1]");
  }
  const Eigen::Matrix3d r = m.topLeftCorner<3, 3>();
  const double ortho = (r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (ortho > tolerance) {
    std::ostringstream msg;
    msg << "rotation is not orthonormal (max |R^T R - I| = " << ortho << " > " << tolerance << ")";
    throw Error(ErrorCode::kFormat, where, msg.str());
  }
  const double det = r.determinant();
  if (std::abs(det - 1.0) > tolerance) {
    std::ostringstream msg;
    msg << "rotation has determinant " << det << ", not +1 (a reflection or a scaled matrix)";
    throw Error(ErrorCode::kFormat, where, msg.str());
  }
}

}  // namespace pls4d::alignment
