#pragma once
// Records the public outputs to an MCAP file that `ros2 bag play`, Foxglove and rviz (through a
// bag) read as they would the live topics: profile "ros2", ros2msg schemas, CDR messages.
#include <cstdint>
#include <filesystem>
#include <string>

#include "pls4d/interop/mcap_writer.hpp"
#include "pls4d/interop/point_cloud2.hpp"

namespace pls4d::interop {

inline constexpr const char* kLabelledPointsTopic = "/pls4d/labelled_points";
inline constexpr const char* kInstancesTopic = "/pls4d/instances";

// The offered_qos_profiles channel metadata that the ros2 profile requires, in the form rosbag2
// (Humble) writes: reliable, volatile, keep last 10, infinite deadline/lifespan/lease.
extern const char* const kDefaultOfferedQos;

class LabelledPointsRecorder {
 public:
  // Opens `<path>.partial`; close() renames it to `path` (without close() it stays .partial).
  // Throws pls4d::Error.
  explicit LabelledPointsRecorder(const std::filesystem::path& path, McapWriter::Options options = {},
                                  const std::string& offered_qos = kDefaultOfferedQos);

  // CDR-encodes both messages and writes them with log_time = publish_time = log_time_ns.
  // Throws kInvalidArgument for a negative time, kIo when writing fails.
  void record(const PointCloud2& points, const InstanceArray& instances, std::int64_t log_time_ns);
  void close() { writer_.close(); }

  std::uint32_t recordedScans() const { return sequence_; }
  const McapWriter& writer() const { return writer_; }

 private:
  McapWriter writer_;
  std::uint16_t points_channel_ = 0;
  std::uint16_t instances_channel_ = 0;
  std::uint32_t sequence_ = 0;
};

}  // namespace pls4d::interop
