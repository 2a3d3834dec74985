#include "pls4d/interop/ros_schemas.hpp"

namespace pls4d::interop {
namespace {

// Each dependency follows a line of 80 '=' and its "MSG: pkg/Type" line.
std::string dependency(const char* type, const char* text) {
  return std::string(80, '=') + "\nMSG: " + type + "\n" + text;
}

// The member lines of the upstream ROS 2 (Humble) definitions; the long upstream comments are left
// out since readers ignore them.
constexpr const char* kTime = R"(int32 sec
uint32 nanosec
)";

constexpr const char* kHeader = R"(builtin_interfaces/Time stamp
string frame_id
)";

constexpr const char* kPointField = R"(uint8 INT8    = 1
uint8 UINT8   = 2
uint8 INT16   = 3
uint8 UINT16  = 4
uint8 INT32   = 5
uint8 UINT32  = 6
uint8 FLOAT32 = 7
uint8 FLOAT64 = 8

string name      # Name of field
uint32 offset    # Offset from start of point struct
uint8  datatype  # Datatype enumeration, see above
uint32 count     # How many elements in the field
)";

constexpr const char* kPointCloud2 = R"(std_msgs/Header header

uint32 height
uint32 width

PointField[] fields

bool    is_bigendian # Is this data bigendian?
uint32  point_step   # Length of a point in bytes
uint32  row_step     # Length of a row in bytes
uint8[] data         # Actual point data, size is (row_step*height)

bool is_dense        # True if there are no invalid points
)";

// Mirrors pls4d_msgs::msg::dds_::Instance_ in idl/labelled_points.idl, member for member.
constexpr const char* kInstance = R"(uint32 track_id       # unique over the sequence; the instance part of the labels
uint32 semantic_id    # raw SemanticKITTI class id (10 = car, 30 = person, ...)
uint32 point_count
float32[3] centroid   # m
float32[3] box_min    # axis-aligned box of the instance's points, m
float32[3] box_max
bool has_velocity     # false on a track's first scan
float32[3] velocity   # m/s: centroid motion in the world since the last scan, in this scan's sensor axes
)";

constexpr const char* kInstanceArray = R"(std_msgs/Header header
string sequence_id    # SemanticKITTI sequence name ("08")
uint32 frame          # index of the scan within its sequence
Instance[] instances
)";

}  // namespace

const RosSchema& pointCloud2Schema() {
  static const RosSchema schema{"sensor_msgs/msg/PointCloud2", "ros2msg",
                                std::string(kPointCloud2) + dependency("std_msgs/Header", kHeader) +
                                    dependency("builtin_interfaces/Time", kTime) +
                                    dependency("sensor_msgs/PointField", kPointField)};
  return schema;
}

const RosSchema& instanceArraySchema() {
  static const RosSchema schema{"pls4d_msgs/msg/InstanceArray", "ros2msg",
                                std::string(kInstanceArray) + dependency("std_msgs/Header", kHeader) +
                                    dependency("builtin_interfaces/Time", kTime) +
                                    dependency("pls4d_msgs/Instance", kInstance)};
  return schema;
}

}  // namespace pls4d::interop
