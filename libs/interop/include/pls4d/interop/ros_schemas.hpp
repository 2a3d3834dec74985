#pragma once
// ROS 2 message definitions as MCAP "ros2msg" schemas: the type's .msg text, then each dependency
// after a line of 80 '=' and a line "MSG: pkg/Type", as `ros2 bag` and Foxglove write them.
#include <string>

namespace pls4d::interop {

struct RosSchema {
  std::string name;      // package resource name, e.g. "sensor_msgs/msg/PointCloud2"
  std::string encoding;  // "ros2msg"
  std::string text;      // the concatenated definitions
};

// sensor_msgs/msg/PointCloud2 with std_msgs/Header, builtin_interfaces/Time, sensor_msgs/PointField.
const RosSchema& pointCloud2Schema();
// pls4d_msgs/msg/InstanceArray with pls4d_msgs/Instance, std_msgs/Header, builtin_interfaces/Time;
// the same members as idl/labelled_points.idl.
const RosSchema& instanceArraySchema();

}  // namespace pls4d::interop
