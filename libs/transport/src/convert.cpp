#include "convert.hpp"

#include <cstring>
#include <limits>

#include "idl_sequence.hpp"
#include "pls4d/core/error.hpp"
#include "pls4d/core/label_config.hpp"

namespace pls4d::transport::detail {

static_assert(kSchemaVersion == pls4d_msg_SCHEMA_VERSION,
              "messages.hpp kSchemaVersion must equal SCHEMA_VERSION in idl/pls4d.idl");

namespace {

template <std::size_t N>
void copyString(char (&dst)[N], const std::string& src, const char* field) {
  if (src.size() >= N)
    throw Error(ErrorCode::kInvalidArgument, field,
                "'" + src + "' is longer than " + std::to_string(N - 1) + " characters");
  std::memcpy(dst, src.data(), src.size());
  dst[src.size()] = '\0';
}

template <std::size_t N>
std::string readString(const char (&src)[N]) {
  // string<B> is char[B + 1]: at most B characters even when no terminator comes.
  return std::string(src, strnlen(src, N - 1));
}

void checkSize(std::size_t actual, std::size_t expected, const std::string& where, const char* field) {
  if (actual != expected)
    throw Error(ErrorCode::kFormat, where + "." + field,
                std::to_string(actual) + " values where " + std::to_string(expected) + " were expected");
}

void toIdl(const Header& h, pls4d_msg_Header& out, char (&sensor_id)[65], Scratch& scratch) {
  copyString(sensor_id, h.sensor_id, "header.sensor_id");
  out.schema_version = h.schema_version;
  copyString(out.sequence_id, h.sequence, "header.sequence");
  out.frame = h.frame;
  out.sensor_stamp_ns = h.sensor_stamp_ns;
  if (h.trace.size() > 16) throw Error(ErrorCode::kInvalidArgument, "header.trace", "more than 16 stages");
  scratch.trace.resize(h.trace.size());
  for (std::size_t i = 0; i < h.trace.size(); ++i) {
    copyString(scratch.trace[i].stage, h.trace[i].stage, "header.trace.stage");
    scratch.trace[i].received_ns = h.trace[i].received_ns;
    scratch.trace[i].published_ns = h.trace[i].published_ns;
  }
  borrow(out.trace, scratch.trace, "header.trace");
}

Header fromIdl(const pls4d_msg_Header& in, const char (&sensor_id)[65]) {
  Header h;
  h.schema_version = in.schema_version;
  h.sensor_id = readString(sensor_id);
  h.sequence = readString(in.sequence_id);
  h.frame = in.frame;
  h.sensor_stamp_ns = in.sensor_stamp_ns;
  h.trace.reserve(in.trace._length);
  for (std::uint32_t i = 0; i < in.trace._length; ++i) {
    const auto& s = in.trace._buffer[i];
    h.trace.push_back({readString(s.stage), s.received_ns, s.published_ns});
  }
  return h;
}

template <typename Idl>
PointCloud cloudFromIdl(const Idl& in, const std::string& where) {
  if (in.xyzr._length % PointCloud::kStride != 0)
    throw Error(ErrorCode::kFormat, where + ".xyzr",
                std::to_string(in.xyzr._length) + " values is not a multiple of 4 (x, y, z, remission)");
  PointCloud cloud(copyOut<float>(in.xyzr));
  if (in.time._length != 0) {
    checkSize(in.time._length, cloud.size(), where, "time");
    cloud.time() = copyOut<float>(in.time);
  }
  return cloud;
}

}  // namespace

void toIdl(const RawScan& m, pls4d_msg_RawScan& out, Scratch& scratch) {
  toIdl(m.header, out.header, out.sensor_id, scratch);
  borrow(out.xyzr, m.cloud.raw(), "xyzr");
  borrow(out.time, m.cloud.time(), "time");
}

void fromIdl(const pls4d_msg_RawScan& in, RawScan& out, const std::string& where) {
  out.header = fromIdl(in.header, in.sensor_id);
  out.cloud = cloudFromIdl(in, where);
}

void toIdl(const ScanPose& m, pls4d_msg_ScanPose& out, Scratch& scratch) {
  toIdl(m.header, out.header, out.sensor_id, scratch);
  const auto pose = poseToRowMajor3x4(m.pose);
  std::memcpy(out.pose, pose.data(), sizeof(out.pose));
  for (int i = 0; i < 3; ++i) out.origin[i] = m.origin[i];
  out.min_range = m.min_range;
  out.max_range = m.max_range;
}

void fromIdl(const pls4d_msg_ScanPose& in, ScanPose& out, const std::string&) {
  out.header = fromIdl(in.header, in.sensor_id);
  for (int i = 0; i < 3; ++i) out.origin[i] = in.origin[i];
  std::array<double, 12> pose{};
  std::memcpy(pose.data(), in.pose, sizeof(in.pose));
  out.pose = poseFromRowMajor3x4(pose);
  out.min_range = in.min_range;
  out.max_range = in.max_range;
}

void toIdl(const GroundTruthLabels& m, pls4d_msg_GroundTruthLabels& out, Scratch& scratch) {
  toIdl(m.header, out.header, out.sensor_id, scratch);
  borrow(out.labels, m.labels, "labels");
}

void fromIdl(const pls4d_msg_GroundTruthLabels& in, GroundTruthLabels& out, const std::string&) {
  out.header = fromIdl(in.header, in.sensor_id);
  out.labels = copyOut<std::uint32_t>(in.labels);
}

void toIdl(const Volume4D& m, pls4d_msg_Volume4D& out, Scratch& scratch) {
  toIdl(m.header, out.header, out.sensor_id, scratch);
  out.num_scans = m.num_scans;
  borrow(out.scan_frames, m.scan_frames, "scan_frames");
  borrow(out.scan_points, m.scan_points, "scan_points");
  borrow(out.xyz, m.xyz, "xyz");
  borrow(out.current_invalid, m.current_invalid, "current_invalid");
  borrow(out.past_source_index, m.past_source_index, "past_source_index");
  borrow(out.remission, m.remission, "remission");
  const auto pose = poseToRowMajor3x4(m.sensor_pose);
  std::memcpy(out.sensor_pose, pose.data(), sizeof(out.sensor_pose));
  out.current_scan_size = m.current_scan_size;
  out.skipped = m.skipped;
}

void fromIdl(const pls4d_msg_Volume4D& in, Volume4D& out, const std::string& where) {
  out.header = fromIdl(in.header, in.sensor_id);
  out.num_scans = in.num_scans;
  if (in.xyz._length % 3 != 0) throw Error(ErrorCode::kFormat, where + ".xyz", "not a multiple of 3 values");
  out.scan_frames = copyOut<std::uint32_t>(in.scan_frames);
  out.scan_points = copyOut<std::uint32_t>(in.scan_points);
  out.xyz = copyOut<float>(in.xyz);
  out.current_invalid = copyOut<std::uint32_t>(in.current_invalid);
  out.past_source_index = copyOut<std::uint32_t>(in.past_source_index);
  out.remission = copyOut<std::uint8_t>(in.remission);
  std::array<double, 12> pose{};
  std::memcpy(pose.data(), in.sensor_pose, sizeof(in.sensor_pose));
  out.sensor_pose = poseFromRowMajor3x4(pose);
  out.current_scan_size = in.current_scan_size;
  out.skipped = in.skipped;
}

void toIdl(const NetworkOutput& m, pls4d_msg_NetworkOutput& out, Scratch& scratch) {
  toIdl(m.header, out.header, out.sensor_id, scratch);
  borrow(out.scan_frames, m.scan_frames, "scan_frames");
  borrow(out.scan_points, m.scan_points, "scan_points");
  borrow(out.current_invalid, m.current_invalid, "current_invalid");
  borrow(out.past_source_index, m.past_source_index, "past_source_index");
  borrow(out.semantic_class, m.semantic_class, "semantic_class");
  borrow(out.objectness, m.objectness, "objectness");
  borrow(out.xyz, m.xyz, "xyz");
  out.embedding_dim = m.embedding_dim;
  borrow(out.embedding, m.embedding, "embedding");
  out.variance_dim = m.variance_dim;
  borrow(out.variance, m.variance, "variance");
  out.seed_min_objectness = m.seed_min_objectness;
  out.seeds_current_scan_only = m.seeds_current_scan_only;
  out.current_scan_size = m.current_scan_size;
  out.skipped = m.skipped;
}

void fromIdl(const pls4d_msg_NetworkOutput& in, NetworkOutput& out, const std::string& where) {
  out.header = fromIdl(in.header, in.sensor_id);
  // Objectness, positions and embedding rows come for the thing points only, variance rows for
  // some of them (idl/pls4d.idl; which ones, service::toNetworkOutput checks).
  std::size_t things = 0;
  for (std::uint32_t i = 0; i < in.semantic_class._length; ++i) {
    const int c = in.semantic_class._buffer[i];
    things += c >= LabelConfig::kFirstThing && c <= LabelConfig::kLastThing;
  }
  checkSize(in.objectness._length, things, where, "objectness");
  checkSize(in.xyz._length, things * 3, where, "xyz");
  checkSize(in.embedding._length, things * in.embedding_dim, where, "embedding");
  if (in.variance_dim == 0 ? in.variance._length != 0
                           : in.variance._length % in.variance_dim != 0 || in.variance._length / in.variance_dim > things)
    throw Error(ErrorCode::kFormat, where + ".variance",
                std::to_string(in.variance._length) + " values are not whole rows of variance_dim " +
                    std::to_string(in.variance_dim) + " for at most " + std::to_string(things) + " thing points");
  out.scan_frames = copyOut<std::uint32_t>(in.scan_frames);
  out.scan_points = copyOut<std::uint32_t>(in.scan_points);
  out.current_invalid = copyOut<std::uint32_t>(in.current_invalid);
  out.past_source_index = copyOut<std::uint32_t>(in.past_source_index);
  out.xyz = copyOut<float>(in.xyz);
  out.semantic_class = copyOut<std::uint8_t>(in.semantic_class);
  out.objectness = copyOut<float>(in.objectness);
  out.embedding_dim = in.embedding_dim;
  out.embedding = copyOut<float>(in.embedding);
  out.variance_dim = in.variance_dim;
  out.variance = copyOut<float>(in.variance);
  out.seed_min_objectness = in.seed_min_objectness;
  out.seeds_current_scan_only = in.seeds_current_scan_only;
  out.current_scan_size = in.current_scan_size;
  out.skipped = in.skipped;
}

void toIdl(const LabelledScan& m, pls4d_msg_LabelledScan& out, Scratch& scratch) {
  toIdl(m.header, out.header, out.sensor_id, scratch);
  borrow(out.semantic_class, m.semantic_class, "semantic_class");
  borrow(out.instance_id, m.instance_id, "instance_id");
  out.invalid_points = m.invalid_points;
  out.skipped = m.skipped;
}

void fromIdl(const pls4d_msg_LabelledScan& in, LabelledScan& out, const std::string& where) {
  out.header = fromIdl(in.header, in.sensor_id);
  checkSize(in.instance_id._length, in.semantic_class._length, where, "instance_id");
  out.semantic_class = copyOut<std::uint8_t>(in.semantic_class);
  out.instance_id = copyOut<std::uint32_t>(in.instance_id);
  out.invalid_points = in.invalid_points;
  out.skipped = in.skipped;
}

void toIdl(const ScanFeedback& m, pls4d_msg_ScanFeedback& out, Scratch& scratch) {
  toIdl(m.header, out.header, out.sensor_id, scratch);
  borrow(out.semantic_class, m.semantic_class, "semantic_class");
  borrow(out.objectness, m.objectness, "objectness");
  out.skipped = m.skipped;
}

void fromIdl(const pls4d_msg_ScanFeedback& in, ScanFeedback& out, const std::string& where) {
  out.header = fromIdl(in.header, in.sensor_id);
  checkSize(in.objectness._length, in.semantic_class._length, where, "objectness");
  out.semantic_class = copyOut<std::uint8_t>(in.semantic_class);
  out.objectness = copyOut<float>(in.objectness);
  out.skipped = in.skipped;
}

void toIdl(const MetricsReport& m, pls4d_msg_MetricsReport& out, Scratch& scratch) {
  toIdl(m.header, out.header, out.sensor_id, scratch);
  out.frames_evaluated = m.frames_evaluated;
  if (m.names.size() != m.values.size())
    throw Error(ErrorCode::kInvalidArgument, "MetricsReport.values", "names and values differ in length");
  if (m.names.size() > 256) throw Error(ErrorCode::kInvalidArgument, "MetricsReport.names", "more than 256");
  scratch.names.resize(m.names.size());
  for (std::size_t i = 0; i < m.names.size(); ++i) {
    char name[33];
    copyString(name, m.names[i], "MetricsReport.names");
    std::memcpy(scratch.names[i].data(), name, sizeof(name));
  }
  out.names._maximum = out.names._length = static_cast<std::uint32_t>(scratch.names.size());
  out.names._buffer = reinterpret_cast<char(*)[33]>(scratch.names.data());
  out.names._release = false;
  borrow(out.values, m.values, "values");
}

void fromIdl(const pls4d_msg_MetricsReport& in, MetricsReport& out, const std::string& where) {
  out.header = fromIdl(in.header, in.sensor_id);
  out.frames_evaluated = in.frames_evaluated;
  checkSize(in.values._length, in.names._length, where, "values");
  out.names.clear();
  for (std::uint32_t i = 0; i < in.names._length; ++i) out.names.push_back(readString(in.names._buffer[i]));
  out.values = copyOut<double>(in.values);
}

void toIdl(const StageTiming& m, pls4d_msg_StageTiming& out, Scratch& scratch) {
  toIdl(m.header, out.header, out.sensor_id, scratch);
  copyString(out.stage, m.stage, "StageTiming.stage");
  out.processing_ms = m.processing_ms;
  out.latency_ms = m.latency_ms;
}

void fromIdl(const pls4d_msg_StageTiming& in, StageTiming& out, const std::string&) {
  out.header = fromIdl(in.header, in.sensor_id);
  out.stage = readString(in.stage);
  out.processing_ms = in.processing_ms;
  out.latency_ms = in.latency_ms;
}

void toIdl(const ServiceStatus& m, pls4d_msg_ServiceStatus& out, Scratch& scratch) {
  toIdl(m.header, out.header, out.sensor_id, scratch);
  copyString(out.service, m.service, "ServiceStatus.service");
  copyString(out.host, m.host, "ServiceStatus.host");
  out.pid = m.pid;
  copyString(out.state, m.state, "ServiceStatus.state");
  out.frames_processed = m.frames_processed;
  out.frames_dropped = m.frames_dropped;
  out.started_ns = m.started_ns;
  out.stamp_ns = m.stamp_ns;
  out.busy_since_ns = m.busy_since_ns;
  copyString(out.last_error, m.last_error, "ServiceStatus.last_error");
}

void fromIdl(const pls4d_msg_ServiceStatus& in, ServiceStatus& out, const std::string&) {
  out.header = fromIdl(in.header, in.sensor_id);
  out.service = readString(in.service);
  out.host = readString(in.host);
  out.pid = in.pid;
  out.state = readString(in.state);
  out.frames_processed = in.frames_processed;
  out.frames_dropped = in.frames_dropped;
  out.started_ns = in.started_ns;
  out.stamp_ns = in.stamp_ns;
  out.busy_since_ns = in.busy_since_ns;
  out.last_error = readString(in.last_error);
}

}  // namespace pls4d::transport::detail
