#include "pls4d/service/stage_messages.hpp"

#include <algorithm>
#include <string>

#include "pls4d/core/error.hpp"
#include "pls4d/volume/volume_options.hpp"

namespace pls4d::service {
namespace {

void expectSize(std::size_t got, std::size_t want, const std::string& where) {
  if (got != want) {
    throw Error(ErrorCode::kMismatch, where, std::to_string(got) + " values, expected " + std::to_string(want));
  }
}

// A point's offset t as an index into a window of `scans`. Checked as a float: converting NaN,
// a negative or a too large float to an integer is undefined behaviour.
std::size_t scanOffset(float t, std::size_t scans, const char* field) {
  if (!(t >= 0.0f && t < static_cast<float>(scans)))
    throw Error(ErrorCode::kMismatch, field,
                "offset " + std::to_string(t) + " outside a window of " + std::to_string(scans) + " scans");
  return static_cast<std::size_t>(t);
}

// frames[o] and scan_begin from the per-point offsets t (points are ordered by offset).
bool isThingClass(std::uint8_t learning) {
  return learning >= LabelConfig::kFirstThing && learning <= LabelConfig::kLastThing;
}

std::size_t thingCount(const std::vector<std::uint8_t>& semantic) {
  return static_cast<std::size_t>(std::count_if(semantic.begin(), semantic.end(), isThingClass));
}

// Back to one row per point; the other points' rows are 0 (never read).
std::vector<float> denseRows(const std::vector<float>& rows, const std::vector<std::uint8_t>& semantic,
                             std::size_t dim) {
  std::vector<float> dense(semantic.size() * dim, 0.0f);
  std::size_t r = 0;
  for (std::size_t i = 0; i < semantic.size(); ++i) {
    if (!isThingClass(semantic[i])) continue;
    std::copy_n(rows.begin() + r * dim, dim, dense.begin() + i * dim);
    ++r;
  }
  return dense;
}

// frames and scan_begin of a volume whose points are in window order (by offset t), from the
// message's frame of each scan. `field` names the message for errors.
void rebuildWindow(volume::Volume& v, const std::vector<std::uint32_t>& scan_frames, FrameIndex current,
                   const std::string& field) {
  // The count sizes the arrays below: a message must not make them gigabytes.
  if (scan_frames.size() > static_cast<std::size_t>(volume::kMaxTau))
    throw Error(ErrorCode::kMismatch, field + ".scan_frames",
                std::to_string(scan_frames.size()) + " scans, a volume has at most " + std::to_string(volume::kMaxTau));
  if (!scan_frames.empty() && scan_frames[0] != current)
    throw Error(ErrorCode::kMismatch, field + ".scan_frames",
                "offset 0 is frame " + std::to_string(scan_frames[0]) + ", the header's frame is " + std::to_string(current));
  const std::size_t scans = std::max<std::size_t>(scan_frames.size(), 1);
  v.frames.assign(scan_frames.begin(), scan_frames.end());
  if (v.frames.empty()) v.frames.push_back(current);
  v.scan_begin.assign(scans + 1, 0);
  std::vector<std::size_t> counts(scans, 0);
  std::size_t previous = 0;
  for (float t : v.t) {
    const std::size_t o = scanOffset(t, scans, (field + ".xyzt").c_str());
    if (o < previous) throw Error(ErrorCode::kMismatch, field + ".xyzt", "points are not in window order (by offset t)");
    previous = o;
    ++counts[o];
  }
  v.source_frame.resize(v.t.size());
  for (std::size_t i = 0; i < v.t.size(); ++i) v.source_frame[i] = v.frames[static_cast<std::size_t>(v.t[i])];
  for (std::size_t o = 0; o < scans; ++o) {
    v.scan_begin[o + 1] = v.scan_begin[o] + counts[o];
    if (o > 0 && counts[o] == 0) v.skipped_offsets.push_back(static_cast<int>(o));
  }
}

void splitXyzt(const std::vector<float>& xyzt, volume::Volume& v) {
  const std::size_t n = xyzt.size() / 4;
  v.xyz.resize(n * 3);
  v.t.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    v.xyz[i * 3 + 0] = xyzt[i * 4 + 0];
    v.xyz[i * 3 + 1] = xyzt[i * 4 + 1];
    v.xyz[i * 3 + 2] = xyzt[i * 4 + 2];
    v.t[i] = xyzt[i * 4 + 3];
  }
}

// A current scan smaller than its points in the volume cannot be (0 = the whole scan is there).
std::size_t checkedScanSize(std::uint32_t size, const volume::Volume& v, const char* field) {
  if (size != 0 && size < v.currentSize()) {
    throw Error(ErrorCode::kMismatch, field,
                std::to_string(size) + " is less than the " + std::to_string(v.currentSize()) + " current points");
  }
  return size;
}

std::vector<float> joinXyzt(const volume::Volume& v) {
  const std::size_t n = v.size();
  std::vector<float> xyzt(n * 4);
  for (std::size_t i = 0; i < n; ++i) {
    xyzt[i * 4 + 0] = v.xyz[i * 3 + 0];
    xyzt[i * 4 + 1] = v.xyz[i * 3 + 1];
    xyzt[i * 4 + 2] = v.xyz[i * 3 + 2];
    xyzt[i * 4 + 3] = v.t[i];
  }
  return xyzt;
}

}  // namespace

alignment::AlignedScan toAlignedScan(const transport::AlignedScan& msg) {
  expectSize(msg.sensor_z.size(), msg.cloud.size(), "AlignedScan.sensor_z");
  alignment::AlignedScan s;
  s.id = {msg.header.sequence, msg.header.frame};
  s.world_points = msg.cloud;
  s.sensor_z = msg.sensor_z;
  s.pose = msg.pose;
  s.origin = msg.origin;
  s.pose_in_origin = msg.pose;
  s.pose_in_origin.translation() = msg.pose.translation() - msg.origin;  // as Aligner::align
  s.stamp = static_cast<double>(msg.header.sensor_stamp_ns) * 1e-9;
  for (std::size_t i = 0; i < s.size(); ++i) s.invalid_points += s.valid(i) ? 0 : 1;  // NaN marks them
  return s;
}

transport::Volume4D toVolumeMessage(const volume::Volume& volume, transport::Header header) {
  transport::Volume4D m;
  m.header = std::move(header);
  m.num_scans = static_cast<std::uint32_t>(volume.frames.size());
  m.scan_frames.assign(volume.frames.begin(), volume.frames.end());
  m.xyzt = joinXyzt(volume);
  m.source_index = volume.source_index;
  m.feature_dim = 1;
  m.features = volume.z_sensor;
  m.current_scan_size = static_cast<std::uint32_t>(volume.currentScanSize());
  return m;
}

volume::Volume toVolume(const transport::Volume4D& msg) {
  const std::size_t n = msg.xyzt.size() / 4;
  expectSize(msg.xyzt.size(), n * 4, "Volume4D.xyzt");
  expectSize(msg.source_index.size(), n, "Volume4D.source_index");
  if (!msg.scan_frames.empty() || msg.num_scans != 0) expectSize(msg.scan_frames.size(), msg.num_scans, "Volume4D.scan_frames");
  if (msg.feature_dim != 1) throw Error(ErrorCode::kMismatch, "Volume4D.feature_dim", "expected 1 (z_sensor)");
  expectSize(msg.features.size(), n, "Volume4D.features");
  volume::Volume v;
  v.sequence = msg.header.sequence;
  splitXyzt(msg.xyzt, v);
  v.z_sensor = msg.features;
  v.source_index = msg.source_index;
  rebuildWindow(v, msg.scan_frames, msg.header.frame, "Volume4D");
  v.current_scan_size = checkedScanSize(msg.current_scan_size, v, "Volume4D.current_scan_size");
  return v;
}

namespace {

template <typename T>
void appendRow(std::vector<T>& to, const std::vector<T>& from, std::size_t i, std::size_t dim) {
  to.insert(to.end(), from.begin() + static_cast<std::ptrdiff_t>(i * dim),
            from.begin() + static_cast<std::ptrdiff_t>((i + 1) * dim));
}

}  // namespace

transport::NetworkOutput toOutputMessage(const volume::Volume& volume, const model::NetworkOutput& out,
                                         transport::Header header) {
  const std::size_t n = volume.size();
  expectSize(out.size(), n, "NetworkOutput.objectness");
  expectSize(out.semantic.size(), n, "NetworkOutput.semantic_class");
  const auto dim = static_cast<std::size_t>(std::max(out.embedding_dim, 0));
  expectSize(out.embedding.size(), n * dim, "NetworkOutput.embedding");
  if (n > 0 && out.variance.size() % n != 0)
    throw Error(ErrorCode::kMismatch, "NetworkOutput.variance", "not a whole number of rows per point");
  const std::size_t variance_dim = n > 0 ? out.variance.size() / n : 0;
  transport::NetworkOutput m;
  m.header = std::move(header);
  m.scan_frames.assign(volume.frames.begin(), volume.frames.end());
  for (std::size_t o = 0; o + 1 < volume.scan_begin.size(); ++o)
    m.scan_points.push_back(static_cast<std::uint32_t>(volume.scan_begin[o + 1] - volume.scan_begin[o]));
  m.source_index = volume.source_index;
  m.semantic_class = out.semantic;
  m.class_probability = out.semantic_probability;
  m.objectness = out.objectness;
  m.embedding_dim = static_cast<std::uint32_t>(dim);
  m.variance_dim = static_cast<std::uint32_t>(variance_dim);
  const std::size_t things = thingCount(out.semantic);
  m.xyz.reserve(things * 3);
  m.embedding.reserve(things * dim);
  m.variance.reserve(things * variance_dim);
  for (std::size_t i = 0; i < n; ++i) {
    if (!isThingClass(out.semantic[i])) continue;
    appendRow(m.xyz, volume.xyz, i, 3);
    appendRow(m.embedding, out.embedding, i, dim);
    appendRow(m.variance, out.variance, i, variance_dim);
  }
  m.current_scan_size = static_cast<std::uint32_t>(volume.currentScanSize());
  return m;
}

volume::Volume toVolume(const transport::NetworkOutput& msg) {
  const std::size_t n = msg.source_index.size();
  expectSize(msg.semantic_class.size(), n, "NetworkOutput.semantic_class");
  expectSize(msg.xyz.size(), thingCount(msg.semantic_class) * 3, "NetworkOutput.xyz");
  expectSize(msg.scan_points.size(), msg.scan_frames.size(), "NetworkOutput.scan_points");
  std::size_t total = 0;  // summed in 64 bits: the counts are any 32-bit values
  for (std::uint32_t c : msg.scan_points) total += c;
  if (!msg.scan_points.empty() || n > 0) expectSize(total, n, "NetworkOutput.scan_points");
  volume::Volume v;
  v.sequence = msg.header.sequence;
  v.xyz.assign(n * 3, 0.0f);  // the other points are never clustered
  v.t.reserve(n);
  for (std::size_t o = 0; o < msg.scan_points.size(); ++o) v.t.insert(v.t.end(), msg.scan_points[o], static_cast<float>(o));
  std::size_t row = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!isThingClass(msg.semantic_class[i])) continue;
    std::copy_n(msg.xyz.begin() + static_cast<std::ptrdiff_t>(row * 3), 3, v.xyz.begin() + static_cast<std::ptrdiff_t>(i * 3));
    ++row;
  }
  v.source_index = msg.source_index;
  rebuildWindow(v, msg.scan_frames, msg.header.frame, "NetworkOutput");
  v.current_scan_size = checkedScanSize(msg.current_scan_size, v, "NetworkOutput.current_scan_size");
  return v;
}

model::NetworkOutput toNetworkOutput(const transport::NetworkOutput& msg) {
  const std::size_t n = msg.objectness.size();
  expectSize(msg.semantic_class.size(), n, "NetworkOutput.semantic_class");
  expectSize(msg.class_probability.size(), n, "NetworkOutput.class_probability");
  const std::size_t things = thingCount(msg.semantic_class);
  expectSize(msg.embedding.size(), things * msg.embedding_dim, "NetworkOutput.embedding");
  expectSize(msg.variance.size(), things * msg.variance_dim, "NetworkOutput.variance");
  // The dims size the dense arrays below (points x dim): with no thing points every size check
  // passes, so they are bounded by themselves. The clustering reads variance rows of dim + 4.
  if (msg.embedding_dim > static_cast<std::uint32_t>(model::kMaxEmbeddingDim))
    throw Error(ErrorCode::kMismatch, "NetworkOutput.embedding_dim",
                std::to_string(msg.embedding_dim) + " is larger than any network's (" +
                    std::to_string(model::kMaxEmbeddingDim) + ")");
  if (n > 0 && msg.variance_dim != msg.embedding_dim + 4)
    throw Error(ErrorCode::kMismatch, "NetworkOutput.variance_dim",
                std::to_string(msg.variance_dim) + ", where embedding_dim + 4 = " + std::to_string(msg.embedding_dim + 4) +
                    " was expected");
  model::NetworkOutput out;
  out.embedding_dim = static_cast<int>(msg.embedding_dim);
  out.semantic = msg.semantic_class;
  out.semantic_probability = msg.class_probability;
  out.objectness = msg.objectness;
  out.embedding = denseRows(msg.embedding, msg.semantic_class, msg.embedding_dim);
  out.variance = denseRows(msg.variance, msg.semantic_class, msg.variance_dim);
  return out;
}

transport::LabelledScan toLabelledMessage(const pipeline::TrackOutput& out, transport::Header header) {
  const std::size_t m = out.scan.labels.size();
  transport::LabelledScan msg;
  msg.header = std::move(header);
  msg.semantic_class = out.feedback.learning_class;
  msg.instance_id.resize(m);
  for (std::size_t i = 0; i < m; ++i) msg.instance_id[i] = instanceOf(out.scan.labels[i]);
  msg.objectness = out.scan.objectness;
  msg.confidence = out.scan.confidence;
  msg.invalid_points = static_cast<std::uint32_t>(out.scan.invalid_points);
  return msg;
}

volume::ScanPredictions toPredictions(const transport::LabelledScan& msg) {
  expectSize(msg.objectness.size(), msg.semantic_class.size(), "LabelledScan.objectness");
  return {msg.objectness, msg.semantic_class};
}

std::vector<std::uint32_t> toRawLabels(const transport::LabelledScan& msg, const LabelConfig& labels) {
  expectSize(msg.instance_id.size(), msg.semantic_class.size(), "LabelledScan.instance_id");
  std::vector<std::uint32_t> raw(msg.semantic_class.size());
  for (std::size_t i = 0; i < raw.size(); ++i) raw[i] = encodeLabel(labels.toRaw(msg.semantic_class[i]), msg.instance_id[i]);
  return raw;
}

template <typename T>
static std::size_t bytes(const std::vector<T>& v) {
  return v.size() * sizeof(T);
}

std::size_t payloadBytes(const transport::Volume4D& m) {
  return bytes(m.scan_frames) + bytes(m.xyzt) + bytes(m.source_index) + bytes(m.features);
}

std::size_t payloadBytes(const transport::NetworkOutput& m) {
  return bytes(m.scan_frames) + bytes(m.scan_points) + bytes(m.xyz) + bytes(m.source_index) + bytes(m.semantic_class) +
         bytes(m.class_probability) + bytes(m.objectness) + bytes(m.embedding) + bytes(m.variance);
}

std::size_t payloadBytes(const transport::LabelledScan& m) {
  return bytes(m.semantic_class) + bytes(m.instance_id) + bytes(m.objectness) + bytes(m.confidence);
}

transport::Volume4D skippedVolumeMessage(transport::Header header, std::uint32_t scan_size) {
  transport::Volume4D m;
  m.header = std::move(header);
  m.current_scan_size = scan_size;
  m.skipped = true;
  return m;
}

transport::NetworkOutput skippedOutputMessage(const transport::Volume4D& skipped) {
  transport::NetworkOutput m;
  m.header = skipped.header;
  m.current_scan_size = skipped.current_scan_size;
  m.skipped = true;
  return m;
}

transport::LabelledScan skippedLabelledMessage(const transport::NetworkOutput& skipped) {
  const std::size_t n = skipped.current_scan_size;
  transport::LabelledScan m;
  m.header = skipped.header;
  m.semantic_class.assign(n, 0);
  m.instance_id.assign(n, 0);
  m.objectness.assign(n, 0.0f);
  m.confidence.assign(n, 0.0f);
  m.skipped = true;
  return m;
}

transport::MetricsReport toMetricsMessage(const metrics::EvalSummary& summary, const transport::Header& header) {
  transport::MetricsReport r;
  r.header = header;
  r.header.trace.clear();
  r.frames_evaluated = static_cast<std::uint32_t>(summary.frames);
  auto add = [&r](const char* name, double v) {
    r.names.emplace_back(name);
    r.values.push_back(v);
  };
  if (summary.lstq) {
    add("LSTQ", summary.lstq->lstq);
    add("S_assoc", summary.lstq->s_assoc);
    add("S_cls", summary.lstq->s_cls);
    add("IoU_things", summary.lstq->iou_things);
    add("IoU_stuff", summary.lstq->iou_stuff);
  }
  if (summary.panoptic) {
    add("PQ", summary.panoptic->pq);
    add("mIoU", summary.panoptic->miou);
  }
  return r;
}

}  // namespace pls4d::service
