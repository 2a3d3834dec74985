#pragma once
// sensor_msgs/msg/PointCloud2 and the pls4d instance list as plain C++ values: what the public
// output topics carry, what MCAP recordings hold and what the CDR encoder writes. No DDS here.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace pls4d::interop {

// builtin_interfaces/msg/Time.
struct RosTime {
  std::int32_t sec = 0;
  std::uint32_t nanosec = 0;
  static RosTime fromNanoseconds(std::int64_t ns);
  std::int64_t toNanoseconds() const { return static_cast<std::int64_t>(sec) * 1'000'000'000 + nanosec; }
  bool operator==(const RosTime& o) const { return sec == o.sec && nanosec == o.nanosec; }
};

// std_msgs/msg/Header.
struct RosHeader {
  RosTime stamp;
  std::string frame_id;
  bool operator==(const RosHeader& o) const { return stamp == o.stamp && frame_id == o.frame_id; }
};

// sensor_msgs/msg/PointField; datatype constants as in the message definition.
struct PointField {
  static constexpr std::uint8_t kUint32 = 6;
  static constexpr std::uint8_t kFloat32 = 7;
  std::string name;
  std::uint32_t offset = 0;
  std::uint8_t datatype = 0;
  std::uint32_t count = 1;
  bool operator==(const PointField& o) const {
    return name == o.name && offset == o.offset && datatype == o.datatype && count == o.count;
  }
};

// sensor_msgs/msg/PointCloud2 (unordered cloud: height 1).
struct PointCloud2 {
  RosHeader header;
  std::uint32_t height = 1;
  std::uint32_t width = 0;
  std::vector<PointField> fields;
  bool is_bigendian = false;
  std::uint32_t point_step = 0;
  std::uint32_t row_step = 0;
  std::vector<std::uint8_t> data;
  bool is_dense = true;
  bool operator==(const PointCloud2& o) const {
    return header == o.header && height == o.height && width == o.width && fields == o.fields &&
           is_bigendian == o.is_bigendian && point_step == o.point_step && row_step == o.row_step &&
           data == o.data && is_dense == o.is_dense;
  }
};

// pls4d_msgs/msg/Instance: one tracked instance in one scan, in the header's frame (the sensor).
struct Instance {
  std::uint32_t track_id = 0;     // unique over the sequence
  std::uint32_t semantic_id = 0;  // raw SemanticKITTI class id (e.g. 10 = car)
  std::uint32_t point_count = 0;
  std::array<float, 3> centroid{};
  std::array<float, 3> box_min{};  // axis-aligned box of the instance's points
  std::array<float, 3> box_max{};
  bool has_velocity = false;       // false on a track's first scan
  std::array<float, 3> velocity{};  // m/s, centroid motion in the world, sensor axes of this scan
  bool operator==(const Instance& o) const {
    return track_id == o.track_id && semantic_id == o.semantic_id && point_count == o.point_count &&
           centroid == o.centroid && box_min == o.box_min && box_max == o.box_max &&
           has_velocity == o.has_velocity && velocity == o.velocity;
  }
};

// pls4d_msgs/msg/InstanceArray: every instance of one scan.
struct InstanceArray {
  RosHeader header;
  std::string sequence_id;
  std::uint32_t frame = 0;
  std::vector<Instance> instances;
  bool operator==(const InstanceArray& o) const {
    return header == o.header && sequence_id == o.sequence_id && frame == o.frame && instances == o.instances;
  }
};

}  // namespace pls4d::interop
