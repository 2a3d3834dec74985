#pragma once
// pls4d_client: pls4d's labelled scans as PCL clouds, straight from DDS. pls4d publishes each
// scan on the ROS 2 topic /pls4d/labelled_points (DDS topic rt/pls4d/labelled_points, type
// sensor_msgs::msg::dds_::PointCloud2_, see share/pls4d_client/labelled_points.idl); a Listener
// subscribes to it and returns one pcl::PointCloud<pcl::PointXYZRGBL> per scan. Needs only
// Cyclone DDS and PCL (find_package(pls4d_client)); the DDS configuration is the user's own
// (CYCLONEDDS_URI as set, or Cyclone's defaults).
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

// The library is built with hidden symbols; this is its public surface.
#define PLS4D_CLIENT_API __attribute__((visibility("default")))

namespace pls4d_client {

// Everything the library throws: DDS refused an entity, ROS_DOMAIN_ID is not a domain id.
class PLS4D_CLIENT_API Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline constexpr const char* kDefaultTopic = "rt/pls4d/labelled_points";

enum class Reliability {
  kBestEffort,  // ROS 2's sensor-data QoS: a slow reader skips scans instead of slowing pls4d
  kReliable,    // every scan pls4d publishes while the reader keeps up (the writer must be reliable too)
};

struct ListenerOptions {
  std::optional<std::uint32_t> domain;  // DDS domain; default: $ROS_DOMAIN_ID, else 0 (as ROS 2)
  std::string topic = kDefaultTopic;
  Reliability reliability = Reliability::kBestEffort;
  std::uint32_t depth = 5;  // keep-last history: scans held until next() takes them
  // Called with a message naming the topic and the field for every sample that cannot be read
  // (a required field missing or mistyped, data shorter or longer than width*height*point_step);
  // the sample is skipped and the listener goes on. Default: the message on stderr.
  std::function<void(const std::string& message)> on_rejected;
};

// One scan. cloud.header carries the stamp too (PCL's microseconds) and frame_id.
struct LabelledScan {
  // label: the .label value, raw SemanticKITTI class id | instance id << 16; rgb: the published
  // colour (class colour, or the instance's own for things).
  pcl::PointCloud<pcl::PointXYZRGBL> cloud;
  std::int32_t sec = 0;  // header.stamp: the scan's sensor time
  std::uint32_t nanosec = 0;
  std::string frame_id;
};

inline std::uint32_t semanticOf(std::uint32_t label) { return label & 0xFFFFu; }
inline std::uint32_t instanceOf(std::uint32_t label) { return label >> 16; }

// $ROS_DOMAIN_ID, or 0 when unset or empty; throws Error when it is not a number in 0..232.
PLS4D_CLIENT_API std::uint32_t defaultDomain();

// A DDS participant and a reader of the topic, alive as long as the object. Not thread-safe:
// call next() from one thread.
class PLS4D_CLIENT_API Listener {
 public:
  // Throws Error naming the topic when DDS refuses the participant, topic or reader.
  explicit Listener(ListenerOptions options = {});
  ~Listener();
  Listener(Listener&&) noexcept;
  Listener& operator=(Listener&&) noexcept;
  Listener(const Listener&) = delete;
  Listener& operator=(const Listener&) = delete;

  // The next scan, waiting at most `timeout` for it (milliseconds::max(): no limit); nullopt
  // when none came. Samples that cannot be read go to on_rejected and are skipped.
  std::optional<LabelledScan> next(std::chrono::milliseconds timeout);

  std::uint32_t domain() const;
  const std::string& topic() const;
  int matchedPublishers() const;       // writers of the topic this reader has discovered
  std::uint64_t rejectedSamples() const;  // samples skipped so far

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pls4d_client
