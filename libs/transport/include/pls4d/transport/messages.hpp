#pragma once
// C++ counterparts of the DDS messages in idl/pls4d.idl. Services build and read these; only
// libs/transport converts them to and from the generated C types (src/convert.cpp).
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "pls4d/core/ids.hpp"
#include "pls4d/core/point_cloud.hpp"
#include "pls4d/core/pose.hpp"
#include "pls4d/interop/point_cloud2.hpp"

namespace pls4d::transport {

// Must equal SCHEMA_VERSION in idl/pls4d.idl (a static_assert in src/convert.cpp checks it).
inline constexpr std::uint32_t kSchemaVersion = 8;

// One stage's visit of a frame, CLOCK_REALTIME nanoseconds.
struct StageStamp {
  std::string stage;  // at most 32 characters
  std::int64_t received_ns = 0;
  std::int64_t published_ns = 0;
  bool operator==(const StageStamp& o) const {
    return stage == o.stage && received_ns == o.received_ns && published_ns == o.published_ns;
  }
};

// Carried by every message. sensor_id is the DDS key (and the partition name by convention).
struct Header {
  std::uint32_t schema_version = kSchemaVersion;  // set by the writer's build; checked by readers
  std::string sensor_id;                          // at most 64 characters
  SequenceId sequence;                            // at most 64 characters
  FrameIndex frame = 0;
  std::int64_t sensor_stamp_ns = 0;
  std::vector<StageStamp> trace;  // at most 16 entries
  bool operator==(const Header& o) const {
    return schema_version == o.schema_version && sensor_id == o.sensor_id && sequence == o.sequence &&
           frame == o.frame && sensor_stamp_ns == o.sensor_stamp_ns && trace == o.trace;
  }
};

struct RawScan {
  Header header;
  PointCloud cloud;  // with optional per-point time
  bool operator==(const RawScan& o) const { return header == o.header && cloud == o.cloud; }
};

// The pose of a scan (idl/pls4d.idl ScanPose): its points are the RawScan of the same frame.
struct ScanPose {
  Header header;
  Pose pose = Pose::Identity();  // sensor to absolute world
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  double min_range = 0.0, max_range = 0.0;  // the aligner's validity range, m
  bool operator==(const ScanPose& o) const {
    return header == o.header && pose.matrix() == o.pose.matrix() && origin == o.origin &&
           min_range == o.min_range && max_range == o.max_range;
  }
};

struct GroundTruthLabels {
  Header header;
  std::vector<std::uint32_t> labels;  // SemanticKITTI encoding, one per point
  bool operator==(const GroundTruthLabels& o) const { return header == o.header && labels == o.labels; }
};

// Window fields once per message, an index only for the past-scan points (idl/pls4d.idl).
struct Volume4D {
  Header header;
  std::uint32_t num_scans = 0;
  std::vector<std::uint32_t> scan_frames;        // frame of each scan of the window, by offset t
  std::vector<std::uint32_t> scan_points;        // points of each scan, by offset t
  std::vector<float> xyz;                        // 3 per point
  std::vector<std::uint32_t> current_invalid;    // current-scan raw indices not in the volume, ascending
  std::vector<std::uint32_t> past_source_index;  // 1 per past-scan point
  std::vector<std::uint8_t> remission;           // 1 per point, 1/255 steps (volume::remissionCode)
  Pose sensor_pose = Pose::Identity();  // the current scan's sensor to origin-relative world
  std::uint32_t current_scan_size = 0;  // raw points of the current scan, invalid ones included
  bool skipped = false;  // the sampler skipped the scan (the chain was behind): no points, no window
  bool operator==(const Volume4D& o) const {
    return header == o.header && num_scans == o.num_scans && scan_frames == o.scan_frames &&
           scan_points == o.scan_points && xyz == o.xyz && current_invalid == o.current_invalid &&
           past_source_index == o.past_source_index && remission == o.remission &&
           sensor_pose.matrix() == o.sensor_pose.matrix() && current_scan_size == o.current_scan_size &&
           skipped == o.skipped;
  }
};

// Objectness, positions and embedding rows for the thing points only, variance rows for the seed
// candidates only (idl/pls4d.idl).
struct NetworkOutput {
  Header header;
  std::vector<std::uint32_t> scan_frames;        // as Volume4D
  std::vector<std::uint32_t> scan_points;        // as Volume4D
  std::vector<std::uint32_t> current_invalid;    // as Volume4D
  std::vector<std::uint32_t> past_source_index;  // as Volume4D
  std::vector<std::uint8_t> semantic_class;
  std::vector<float> objectness;  // 1 per thing point
  std::vector<float> xyz;         // 3 per thing point
  std::uint32_t embedding_dim = 0;
  std::vector<float> embedding;
  std::uint32_t variance_dim = 0;
  std::vector<float> variance;  // variance_dim per seed candidate
  float seed_min_objectness = -std::numeric_limits<float>::infinity();  // every thing point
  bool seeds_current_scan_only = false;
  std::uint32_t current_scan_size = 0;
  bool skipped = false;  // as Volume4D: no network pass, no points
  bool operator==(const NetworkOutput& o) const {
    return header == o.header && scan_frames == o.scan_frames && scan_points == o.scan_points &&
           current_invalid == o.current_invalid && past_source_index == o.past_source_index && xyz == o.xyz &&
           semantic_class == o.semantic_class && objectness == o.objectness && embedding_dim == o.embedding_dim &&
           embedding == o.embedding && variance_dim == o.variance_dim && variance == o.variance &&
           seed_min_objectness == o.seed_min_objectness && seeds_current_scan_only == o.seeds_current_scan_only &&
           current_scan_size == o.current_scan_size && skipped == o.skipped;
  }
};

struct LabelledScan {
  Header header;
  std::vector<std::uint8_t> semantic_class;
  std::vector<std::uint32_t> instance_id;
  std::uint32_t invalid_points = 0;  // points outside the validity range, labelled 0
  bool skipped = false;  // skipped by the sampler (the chain was behind): every point labelled 0
  bool operator==(const LabelledScan& o) const {
    return header == o.header && semantic_class == o.semantic_class && instance_id == o.instance_id &&
           invalid_points == o.invalid_points && skipped == o.skipped;
  }
};

// The current scan's predictions back to the sampler (idl/pls4d.idl).
struct ScanFeedback {
  Header header;
  std::vector<std::uint8_t> semantic_class;
  std::vector<float> objectness;
  bool skipped = false;  // skipped by the sampler: no predictions
  bool operator==(const ScanFeedback& o) const {
    return header == o.header && semantic_class == o.semantic_class && objectness == o.objectness &&
           skipped == o.skipped;
  }
};

struct MetricsReport {
  Header header;
  std::uint32_t frames_evaluated = 0;
  std::vector<std::string> names;  // at most 256, each at most 32 characters
  std::vector<double> values;      // same length as names
  bool operator==(const MetricsReport& o) const {
    return header == o.header && frames_evaluated == o.frames_evaluated && names == o.names && values == o.values;
  }
};

struct StageTiming {
  Header header;
  std::string stage;
  double processing_ms = 0.0;
  double latency_ms = 0.0;
  bool operator==(const StageTiming& o) const {
    return header == o.header && stage == o.stage && processing_ms == o.processing_ms &&
           latency_ms == o.latency_ms;
  }
};

// A worker's health (idl/pls4d.idl ServiceStatus); header is the last frame it finished.
struct ServiceStatus {
  Header header;
  std::string service;  // at most 32 characters
  std::string host;     // at most 64
  std::uint32_t pid = 0;
  std::string state;    // at most 16: starting | ready | busy | waiting | stopping
  std::uint64_t frames_processed = 0;
  std::uint64_t frames_dropped = 0;
  std::int64_t started_ns = 0;
  std::int64_t stamp_ns = 0;
  std::int64_t busy_since_ns = 0;  // since when busy or waiting; 0 otherwise
  std::string last_error;          // at most 256 (longer is cut)
  bool operator==(const ServiceStatus& o) const {
    return header == o.header && service == o.service && host == o.host && pid == o.pid && state == o.state &&
           frames_processed == o.frames_processed && frames_dropped == o.frames_dropped &&
           started_ns == o.started_ns && stamp_ns == o.stamp_ns && busy_since_ns == o.busy_since_ns &&
           last_error == o.last_error;
  }
};

// The public, ROS 2-shaped outputs (idl/labelled_points.idl, config/qos.yaml topics
// labelled_points and instances): the plain values of pls4d::interop.
using PointCloud2 = interop::PointCloud2;
using InstanceArray = interop::InstanceArray;

}  // namespace pls4d::transport
