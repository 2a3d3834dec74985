#include "pls4d/volume/sensor_height.hpp"

namespace pls4d::volume {

std::vector<float> sensorHeights(const std::vector<float>& xyz, const Pose& sensor_pose) {
  // Third row of R^T applied to (p - t).
  const Eigen::Vector3d zrow = sensor_pose.linear().col(2);
  const Eigen::Vector3d centre = sensor_pose.translation();
  const std::size_t n = xyz.size() / 3;
  std::vector<float> z(n);
  for (std::size_t i = 0; i < n; ++i) {
    const float* p = xyz.data() + i * 3;
    z[i] = static_cast<float>(zrow.dot(Eigen::Vector3d(p[0], p[1], p[2]) - centre));
  }
  return z;
}

}  // namespace pls4d::volume
