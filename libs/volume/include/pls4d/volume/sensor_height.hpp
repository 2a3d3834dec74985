#pragma once
#include <vector>

#include "pls4d/core/pose.hpp"

namespace pls4d::volume {

// z of each point (N x 3, origin-relative world coordinates) in the sensor frame of
// `sensor_pose` (sensor to origin-relative world): the network's feature [1, z]. Computed in
// double from the float coordinates, so that a volume message needs only the pose to give every
// reader the same features, bit for bit.
std::vector<float> sensorHeights(const std::vector<float>& xyz, const Pose& sensor_pose);

}  // namespace pls4d::volume
