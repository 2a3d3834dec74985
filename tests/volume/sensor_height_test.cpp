#include "pls4d/volume/sensor_height.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "pls4d/alignment/aligner.hpp"

namespace pls4d::volume {
namespace {

// A tilted, turned sensor 10 km from nowhere in particular: the heights of the scan's own points,
// measured back from their aligned (float, origin-relative) positions, are their sensor-frame z.
TEST(SensorHeightTest, AScansOwnPointsGetTheirSensorFrameZBack) {
  Pose pose = Pose::Identity();
  pose.linear() = (Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(0.04, Eigen::Vector3d::UnitX()))
                      .toRotationMatrix();
  pose.translation() = Eigen::Vector3d(7071.0, -7071.5, 3.25);
  PointCloud cloud(200);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const double a = 0.1 * static_cast<double>(i), r = 5.0 + 0.3 * static_cast<double>(i);
    cloud.xyz(i) = Eigen::Vector3f(static_cast<float>(r * std::cos(a)), static_cast<float>(r * std::sin(a)),
                                   static_cast<float>(-1.7 + 0.02 * static_cast<double>(i)));
  }
  alignment::Aligner aligner;
  Pose first = Pose::Identity();
  first.translation() = Eigen::Vector3d(7000.0, -7000.0, 0.0);
  aligner.align({"00", 0}, cloud, first, 0.0);  // fixes the origin
  const auto scan = aligner.align({"00", 1}, cloud, pose, 0.1);
  std::vector<float> xyz;
  for (std::size_t i = 0; i < scan.size(); ++i) {
    const auto p = scan.world_points.xyz(i);
    xyz.insert(xyz.end(), {p.x(), p.y(), p.z()});
  }
  const auto z = sensorHeights(xyz, scan.pose_in_origin);
  ASSERT_EQ(z.size(), cloud.size());
  for (std::size_t i = 0; i < z.size(); ++i) EXPECT_NEAR(z[i], cloud.xyz(i).z(), 2e-5) << i;
  // A point 2 m above the sensor along the sensor's own up axis is at height 2.
  const Eigen::Vector3d up = scan.pose_in_origin * Eigen::Vector3d(0.0, 0.0, 2.0);
  const auto h = sensorHeights({static_cast<float>(up.x()), static_cast<float>(up.y()), static_cast<float>(up.z())},
                               scan.pose_in_origin);
  EXPECT_NEAR(h[0], 2.0f, 1e-5);
}

}  // namespace
}  // namespace pls4d::volume
