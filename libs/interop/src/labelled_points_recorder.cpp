#include "pls4d/interop/labelled_points_recorder.hpp"

#include <utility>

#include "pls4d/core/error.hpp"
#include "pls4d/interop/ros_cdr.hpp"
#include "pls4d/interop/ros_schemas.hpp"

namespace pls4d::interop {

const char* const kDefaultOfferedQos =
    "- history: 1\n"
    "  depth: 10\n"
    "  reliability: 1\n"
    "  durability: 2\n"
    "  deadline:\n"
    "    sec: 9223372036\n"
    "    nsec: 854775807\n"
    "  lifespan:\n"
    "    sec: 9223372036\n"
    "    nsec: 854775807\n"
    "  liveliness: 1\n"
    "  liveliness_lease_duration:\n"
    "    sec: 9223372036\n"
    "    nsec: 854775807\n"
    "  avoid_ros_namespace_conventions: false\n";

LabelledPointsRecorder::LabelledPointsRecorder(const std::filesystem::path& path, McapWriter::Options options,
                                               const std::string& offered_qos)
    : writer_(path, std::move(options)) {
  const std::map<std::string, std::string> metadata{{"offered_qos_profiles", offered_qos}};
  const RosSchema& points = pointCloud2Schema();
  const RosSchema& instances = instanceArraySchema();
  points_channel_ = writer_.addChannel(writer_.addSchema(points.name, points.encoding, points.text),
                                       kLabelledPointsTopic, "cdr", metadata);
  instances_channel_ = writer_.addChannel(writer_.addSchema(instances.name, instances.encoding, instances.text),
                                          kInstancesTopic, "cdr", metadata);
}

void LabelledPointsRecorder::record(const PointCloud2& points, const InstanceArray& instances,
                                    std::int64_t log_time_ns) {
  if (log_time_ns < 0)
    throw Error(ErrorCode::kInvalidArgument, writer_.path().string(),
                "log time " + std::to_string(log_time_ns) + " ns is before the epoch");
  const auto t = static_cast<std::uint64_t>(log_time_ns);
  writer_.write(points_channel_, sequence_, t, t, encodeCdr(points));
  writer_.write(instances_channel_, sequence_, t, t, encodeCdr(instances));
  ++sequence_;
}

}  // namespace pls4d::interop
