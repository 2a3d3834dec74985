#pragma once
// QoS profiles and the topic table, loaded from config/qos.yaml (the single source of values).
#include <cstdint>
#include <map>
#include <string>

namespace pls4d::transport {

enum class Reliability { kReliable, kBestEffort };
enum class History { kKeepAll, kKeepLast };
enum class Durability { kVolatile, kTransientLocal };

// One QoS profile, applied to both the writer and the reader of a topic.
struct QosProfile {
  Reliability reliability = Reliability::kReliable;
  History history = History::kKeepAll;
  std::int32_t depth = 1;                        // keep_last only
  std::int32_t max_samples = -1;                 // -1 = unlimited; bounds KEEP_ALL (backpressure)
  std::int32_t max_instances = -1;
  std::int32_t max_samples_per_instance = -1;
  std::int64_t max_blocking_time_ms = 100;       // how long a reliable write may block when full
  Durability durability = Durability::kVolatile;
  // transient_local only: samples per instance the writer keeps for a reader that joins late
  // (DDS durability_service history keep_last), e.g. a service restarted after a crash.
  std::int32_t durable_depth = 1;
  // Automatic liveliness lease: a writer whose process stops (killed, frozen) is declared not
  // alive this long after its last sign of life, and its instances turn not-alive at every
  // reader. 0: Cyclone's default (infinite; only the participant's lease applies).
  std::int64_t liveliness_lease_ms = 0;
};

// A logical topic ("raw_scan") mapped to its DDS name and profile.
struct TopicConfig {
  std::string name;     // DDS topic name
  std::string profile;  // key into TransportConfig::profiles
  // In the sensor's partition (the pipeline's own topics); false for the public, ROS 2-shaped
  // outputs, which a ROS 2 node reads in the default partition.
  bool partitioned = true;
};

struct TransportConfig {
  std::map<std::string, QosProfile> profiles;
  std::map<std::string, TopicConfig> topics;

  // Throws Error(kConfig) naming the missing profile or topic.
  const QosProfile& profile(const std::string& name) const;
  const TopicConfig& topic(const std::string& key) const;
  const QosProfile& topicProfile(const std::string& key) const { return profile(topic(key).profile); }
};

// Throws Error(kIo) when the file cannot be read, Error(kConfig) naming "<file>: <field>" for
// unknown keys, bad enum values, out-of-range numbers and topics referring to unknown profiles.
TransportConfig loadTransportConfig(const std::string& path);
TransportConfig parseTransportConfig(const std::string& yaml_text, const std::string& source);
// config/qos.yaml from defaultConfigDir().
TransportConfig loadDefaultTransportConfig();

}  // namespace pls4d::transport
