#include "pls4d/service/stage_messages.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "pls4d/alignment/alignment_options.hpp"
#include "pls4d/alignment/pose_check.hpp"
#include "pls4d/alignment/transform_scan.hpp"
#include "pls4d/core/error.hpp"
#include "pls4d/volume/sensor_height.hpp"
#include "pls4d/volume/volume_options.hpp"

namespace pls4d::service {
namespace {

void expectSize(std::size_t got, std::size_t want, const std::string& where) {
  if (got != want) {
    throw Error(ErrorCode::kMismatch, where, std::to_string(got) + " values, expected " + std::to_string(want));
  }
}

bool isThingClass(std::uint8_t learning) {
  return learning >= LabelConfig::kFirstThing && learning <= LabelConfig::kLastThing;
}

std::size_t thingCount(const std::vector<std::uint8_t>& semantic) {
  return static_cast<std::size_t>(std::count_if(semantic.begin(), semantic.end(), isThingClass));
}


// frames, scan_begin and each point's offset t of a volume of `n` points in window order, from
// the message's frame and point count of each scan. `field` names the message for errors.
void rebuildWindow(volume::Volume& v, const std::vector<std::uint32_t>& scan_frames,
                   const std::vector<std::uint32_t>& scan_points, std::size_t n, FrameIndex current,
                   const std::string& field) {
  // The count sizes the arrays below: a message must not make them gigabytes.
  if (scan_frames.size() > static_cast<std::size_t>(volume::kMaxTau))
    throw Error(ErrorCode::kMismatch, field + ".scan_frames",
                std::to_string(scan_frames.size()) + " scans, a volume has at most " + std::to_string(volume::kMaxTau));
  if (!scan_frames.empty() && scan_frames[0] != current)
    throw Error(ErrorCode::kMismatch, field + ".scan_frames",
                "offset 0 is frame " + std::to_string(scan_frames[0]) + ", the header's frame is " + std::to_string(current));
  expectSize(scan_points.size(), scan_frames.size(), field + ".scan_points");
  std::size_t total = 0;  // summed in 64 bits: the counts are any 32-bit values
  for (std::uint32_t c : scan_points) total += c;
  expectSize(total, n, field + ".scan_points");
  v.frames.assign(scan_frames.begin(), scan_frames.end());
  if (v.frames.empty()) v.frames.push_back(current);
  v.scan_begin.assign(v.frames.size() + 1, 0);
  v.t.clear();
  v.t.reserve(n);
  v.source_frame.clear();
  v.source_frame.reserve(n);
  for (std::size_t o = 0; o < scan_points.size(); ++o) {
    v.t.insert(v.t.end(), scan_points[o], static_cast<float>(o));
    v.source_frame.insert(v.source_frame.end(), scan_points[o], v.frames[o]);
    v.scan_begin[o + 1] = v.scan_begin[o] + scan_points[o];
    if (o > 0 && scan_points[o] == 0) v.skipped_offsets.push_back(static_cast<int>(o));
  }
}

// The current scan's raw indices that are not in the volume (its invalid points), ascending: the
// volume holds the others in raw order (volume::VolumeBuilder), so they need no index each.
std::vector<std::uint32_t> currentInvalid(const volume::Volume& v) {
  const std::size_t scan = v.currentScanSize();
  std::vector<std::uint32_t> invalid;
  invalid.reserve(scan - std::min(scan, v.currentSize()));
  std::size_t next = 0;
  for (std::size_t i = 0; i < v.currentSize(); ++i) {
    const std::size_t raw = v.source_index[i];
    if (raw < next || raw >= scan)
      throw Error(ErrorCode::kInvalidArgument, "Volume.source_index[" + std::to_string(i) + "]",
                  "current-scan point " + std::to_string(raw) + " out of raw order (scan of " + std::to_string(scan) +
                      " points)");
    for (; next < raw; ++next) invalid.push_back(static_cast<std::uint32_t>(next));
    next = raw + 1;
  }
  for (; next < scan; ++next) invalid.push_back(static_cast<std::uint32_t>(next));
  return invalid;
}

std::vector<std::uint32_t> pastSourceIndex(const volume::Volume& v) {
  return {v.source_index.begin() + static_cast<std::ptrdiff_t>(v.currentSize()), v.source_index.end()};
}

// Every point's index within its scan from the two message fields; checks the current scan's
// size against them (`field` names the message).
void rebuildSourceIndex(volume::Volume& v, const std::vector<std::uint32_t>& current_invalid,
                        const std::vector<std::uint32_t>& past, std::uint32_t current_scan_size, const std::string& field) {
  const std::size_t current = v.currentSize();
  expectSize(past.size(), v.size() - current, field + ".past_source_index");
  expectSize(current_scan_size, current + current_invalid.size(), field + ".current_scan_size");
  v.source_index.clear();
  v.source_index.reserve(v.size());
  std::size_t next = 0;
  for (std::size_t k = 0; k < current_invalid.size(); ++k) {
    const std::uint32_t skip = current_invalid[k];
    if (skip < next || skip >= current_scan_size)
      throw Error(ErrorCode::kMismatch, field + ".current_invalid[" + std::to_string(k) + "]",
                  std::to_string(skip) + " is not ascending within a scan of " + std::to_string(current_scan_size) +
                      " points");
    for (; next < skip; ++next) v.source_index.push_back(static_cast<std::uint32_t>(next));
    next = static_cast<std::size_t>(skip) + 1;
  }
  for (; next < current_scan_size; ++next) v.source_index.push_back(static_cast<std::uint32_t>(next));
  v.source_index.insert(v.source_index.end(), past.begin(), past.end());
  v.current_scan_size = current_scan_size;
}

}  // namespace

alignment::AlignmentOptions checkScanPose(const transport::RawScan& scan, const transport::ScanPose& pose) {
  const auto& a = scan.header;
  const auto& b = pose.header;
  if (a.sensor_id != b.sensor_id || a.sequence != b.sequence || a.frame != b.frame)
    throw Error(ErrorCode::kMismatch, "ScanPose.header",
                "sensor " + b.sensor_id + " sequence " + b.sequence + " frame " + std::to_string(b.frame) +
                    " paired with the RawScan of sensor " + a.sensor_id + " sequence " + a.sequence + " frame " +
                    std::to_string(a.frame));
  alignment::checkRigidPose(pose.pose, "ScanPose.pose", alignment::AlignmentOptions{}.rotation_tolerance);
  if (!pose.origin.allFinite()) throw Error(ErrorCode::kFormat, "ScanPose.origin", "not finite");
  // Negated comparisons: a NaN fails them too.
  if (!(pose.min_range >= 0.0 && pose.min_range <= pose.max_range && std::isfinite(pose.max_range)))
    throw Error(ErrorCode::kFormat, "ScanPose.min_range/max_range",
                "[" + std::to_string(pose.min_range) + ", " + std::to_string(pose.max_range) +
                    "] is not a validity range (0 <= min_range <= max_range, finite)");
  alignment::AlignmentOptions range;
  range.min_range = pose.min_range;
  range.max_range = pose.max_range;
  return range;
}

alignment::AlignedScan toAlignedScan(const transport::RawScan& scan, const transport::ScanPose& pose) {
  const alignment::AlignmentOptions range = checkScanPose(scan, pose);
  const auto& b = pose.header;
  return alignment::transformScan({b.sequence, b.frame}, scan.cloud, pose.pose, pose.origin,
                                  static_cast<double>(b.sensor_stamp_ns) * 1e-9, range);
}


namespace {

std::vector<std::uint32_t> scanPoints(const volume::Volume& v) {
  std::vector<std::uint32_t> counts;
  for (std::size_t o = 0; o + 1 < v.scan_begin.size(); ++o)
    counts.push_back(static_cast<std::uint32_t>(v.scan_begin[o + 1] - v.scan_begin[o]));
  return counts;
}

}  // namespace

transport::Volume4D toVolumeMessage(const volume::Volume& volume, transport::Header header) {
  transport::Volume4D m;
  m.header = std::move(header);
  m.num_scans = static_cast<std::uint32_t>(volume.frames.size());
  m.scan_frames.assign(volume.frames.begin(), volume.frames.end());
  m.scan_points = scanPoints(volume);
  m.xyz = volume.xyz;
  m.current_invalid = currentInvalid(volume);
  m.past_source_index = pastSourceIndex(volume);
  m.remission = volume.remission;
  m.sensor_pose = volume.sensor_pose;
  m.current_scan_size = static_cast<std::uint32_t>(volume.currentScanSize());
  return m;
}

volume::Volume toVolume(const transport::Volume4D& msg) {
  const std::size_t n = msg.xyz.size() / 3;
  expectSize(msg.xyz.size(), n * 3, "Volume4D.xyz");
  if (!msg.scan_frames.empty() || msg.num_scans != 0) expectSize(msg.scan_frames.size(), msg.num_scans, "Volume4D.scan_frames");
  // The features follow from the pose, as in the builder: a pose that is no rigid motion is refused.
  alignment::checkRigidPose(msg.sensor_pose, "Volume4D.sensor_pose", alignment::AlignmentOptions{}.rotation_tolerance);
  volume::Volume v;
  v.sequence = msg.header.sequence;
  rebuildWindow(v, msg.scan_frames, msg.scan_points, n, msg.header.frame, "Volume4D");
  rebuildSourceIndex(v, msg.current_invalid, msg.past_source_index, msg.current_scan_size, "Volume4D");
  v.xyz = msg.xyz;
  // Empty: a volume without remission (a sensor that gives none); a model that reads it refuses it.
  if (!msg.remission.empty()) expectSize(msg.remission.size(), n, "Volume4D.remission");
  v.remission = msg.remission;
  v.sensor_pose = msg.sensor_pose;
  v.z_sensor = volume::sensorHeights(v.xyz, v.sensor_pose);
  return v;
}

namespace {

template <typename T>
void appendRow(std::vector<T>& to, const std::vector<T>& from, std::size_t i, std::size_t dim) {
  to.insert(to.end(), from.begin() + static_cast<std::ptrdiff_t>(i * dim),
            from.begin() + static_cast<std::ptrdiff_t>((i + 1) * dim));
}

}  // namespace

SeedCandidates seedCandidatesOf(const clustering::ClusteringOptions& options) {
  return {options.seed_min_objectness, options.seeds_from_current_scan};
}

transport::NetworkOutput toOutputMessage(const volume::Volume& volume, const model::NetworkOutput& out,
                                         transport::Header header, const SeedCandidates& seeds) {
  const std::size_t n = volume.size();
  expectSize(out.size(), n, "NetworkOutput.objectness");
  expectSize(out.semantic.size(), n, "NetworkOutput.semantic_class");
  const auto dim = static_cast<std::size_t>(std::max(out.embedding_dim, 0));
  // One row per point, or (`row`) the rows the points name: the network's, one per voxel.
  std::size_t rows = n, variance_dim = 0;
  if (out.row.empty()) {
    expectSize(out.embedding.size(), n * dim, "NetworkOutput.embedding");
    if (n > 0 && out.variance.size() % n != 0)
      throw Error(ErrorCode::kMismatch, "NetworkOutput.variance", "not a whole number of rows per point");
    variance_dim = n > 0 ? out.variance.size() / n : 0;
  } else {
    expectSize(out.row.size(), n, "NetworkOutput.row");
    variance_dim = dim + 4;
    rows = out.variance.size() / variance_dim;
    expectSize(out.variance.size(), rows * variance_dim, "NetworkOutput.variance");
    expectSize(out.embedding.size(), rows * dim, "NetworkOutput.embedding");
  }
  transport::NetworkOutput m;
  m.header = std::move(header);
  m.scan_frames.assign(volume.frames.begin(), volume.frames.end());
  m.scan_points = scanPoints(volume);
  m.current_invalid = currentInvalid(volume);
  m.past_source_index = pastSourceIndex(volume);
  m.semantic_class = out.semantic;
  m.embedding_dim = static_cast<std::uint32_t>(dim);
  m.variance_dim = static_cast<std::uint32_t>(variance_dim);
  m.seed_min_objectness = seeds.min_objectness;
  m.seeds_current_scan_only = seeds.current_scan_only;
  const std::size_t things = thingCount(out.semantic), current = volume.currentSize();
  m.objectness.reserve(things);
  m.xyz.reserve(things * 3);
  m.embedding.reserve(things * dim);
  for (std::size_t i = 0; i < n; ++i) {
    if (!isThingClass(out.semantic[i])) continue;
    const std::size_t r = out.rowOf(i);
    if (r >= rows)
      throw Error(ErrorCode::kMismatch, "NetworkOutput.row",
                  "thing point " + std::to_string(i) + " names row " + std::to_string(r) + " of " + std::to_string(rows));
    m.objectness.push_back(out.objectness[i]);
    appendRow(m.xyz, volume.xyz, i, 3);
    appendRow(m.embedding, out.embedding, r, dim);
    if (seeds.holds(out.objectness[i], i < current)) appendRow(m.variance, out.variance, r, variance_dim);
  }
  m.current_scan_size = static_cast<std::uint32_t>(volume.currentScanSize());
  return m;
}

volume::Volume toVolume(const transport::NetworkOutput& msg) {
  const std::size_t n = msg.semantic_class.size();
  expectSize(msg.xyz.size(), thingCount(msg.semantic_class) * 3, "NetworkOutput.xyz");
  volume::Volume v;
  v.sequence = msg.header.sequence;
  rebuildWindow(v, msg.scan_frames, msg.scan_points, n, msg.header.frame, "NetworkOutput");
  rebuildSourceIndex(v, msg.current_invalid, msg.past_source_index, msg.current_scan_size, "NetworkOutput");
  v.xyz.assign(n * 3, 0.0f);  // the other points are never clustered
  std::size_t row = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!isThingClass(msg.semantic_class[i])) continue;
    std::copy_n(msg.xyz.begin() + static_cast<std::ptrdiff_t>(row * 3), 3, v.xyz.begin() + static_cast<std::ptrdiff_t>(i * 3));
    ++row;
  }
  return v;
}

model::NetworkOutput toNetworkOutput(const transport::NetworkOutput& msg, const SeedCandidates& reader) {
  const std::size_t n = msg.semantic_class.size();
  const std::size_t things = thingCount(msg.semantic_class);
  expectSize(msg.objectness.size(), things, "NetworkOutput.objectness");
  expectSize(msg.embedding.size(), things * msg.embedding_dim, "NetworkOutput.embedding");
  // A seed the tracker may draw must have its variance row in the message.
  if (!(reader.min_objectness >= msg.seed_min_objectness))
    throw Error(ErrorCode::kMismatch, "NetworkOutput.seed_min_objectness",
                "variance rows come for objectness >= " + std::to_string(msg.seed_min_objectness) +
                    ", but this tracker seeds from " + std::to_string(reader.min_objectness) +
                    ": give the inference worker and the tracker the same clustering.yaml");
  if (msg.seeds_current_scan_only && !reader.current_scan_only)
    throw Error(ErrorCode::kMismatch, "NetworkOutput.seeds_current_scan_only",
                "variance rows come for the current scan's points only, but this tracker seeds from every scan: give "
                "the inference worker and the tracker the same clustering.yaml");
  if (n > 0 && msg.scan_points.empty())
    throw Error(ErrorCode::kMismatch, "NetworkOutput.scan_points", "no scans for " + std::to_string(n) + " points");
  const std::size_t current = msg.scan_points.empty() ? 0 : msg.scan_points[0];
  const SeedCandidates sent_seeds{msg.seed_min_objectness, msg.seeds_current_scan_only};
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
  out.objectness.assign(n, 0.0f);
  // The thing rows as they came, each point naming its own: expanding them to one row per point
  // (12 MB per real volume) took the tracker 16-42 ms.
  out.embedding = msg.embedding;
  const std::size_t vdim = msg.variance_dim;
  out.variance.assign(things * vdim, std::numeric_limits<float>::quiet_NaN());
  out.row.assign(n, model::NetworkOutput::kNoRow);
  std::size_t r = 0, sent = 0;
  const std::size_t sent_rows = vdim > 0 ? msg.variance.size() / vdim : 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!isThingClass(msg.semantic_class[i])) continue;
    const float objectness = msg.objectness[r];
    out.objectness[i] = objectness;
    if (sent_seeds.holds(objectness, i < current)) {
      if (sent == sent_rows) break;  // too few rows: counted and refused below
      std::copy_n(msg.variance.begin() + static_cast<std::ptrdiff_t>(sent * vdim), vdim,
                  out.variance.begin() + static_cast<std::ptrdiff_t>(r * vdim));
      ++sent;
    }
    out.row[i] = static_cast<std::uint32_t>(r++);
  }
  if (r != things || sent * vdim != msg.variance.size())
    throw Error(ErrorCode::kMismatch, "NetworkOutput.variance",
                std::to_string(msg.variance.size()) + " values, not variance_dim " + std::to_string(vdim) +
                    " for each seed candidate (objectness >= " + std::to_string(msg.seed_min_objectness) +
                    (msg.seeds_current_scan_only ? ", current scan)" : ")"));
  return out;
}

transport::LabelledScan toLabelledMessage(const pipeline::TrackOutput& out, transport::Header header) {
  const std::size_t m = out.scan.labels.size();
  transport::LabelledScan msg;
  msg.header = std::move(header);
  msg.semantic_class = out.feedback.learning_class;
  msg.instance_id.resize(m);
  for (std::size_t i = 0; i < m; ++i) msg.instance_id[i] = instanceOf(out.scan.labels[i]);
  msg.invalid_points = static_cast<std::uint32_t>(out.scan.invalid_points);
  return msg;
}

transport::ScanFeedback toFeedbackMessage(const volume::ScanPredictions& predictions, transport::Header header) {
  transport::ScanFeedback msg;
  msg.header = std::move(header);
  msg.semantic_class = predictions.learning_class;
  msg.objectness = predictions.objectness;
  return msg;
}

volume::ScanPredictions toPredictions(const transport::ScanFeedback& msg) {
  expectSize(msg.objectness.size(), msg.semantic_class.size(), "ScanFeedback.objectness");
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
  return bytes(m.scan_frames) + bytes(m.scan_points) + bytes(m.xyz) + bytes(m.current_invalid) +
         bytes(m.past_source_index) + bytes(m.remission) + 12 * sizeof(double);  // the pose
}

std::size_t payloadBytes(const transport::NetworkOutput& m) {
  return bytes(m.scan_frames) + bytes(m.scan_points) + bytes(m.current_invalid) + bytes(m.past_source_index) +
         bytes(m.xyz) + bytes(m.semantic_class) + bytes(m.objectness) + bytes(m.embedding) + bytes(m.variance) +
         sizeof(m.seed_min_objectness) + sizeof(m.seeds_current_scan_only);
}

std::size_t payloadBytes(const transport::LabelledScan& m) { return bytes(m.semantic_class) + bytes(m.instance_id); }

std::size_t payloadBytes(const transport::ScanFeedback& m) { return bytes(m.semantic_class) + bytes(m.objectness); }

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
  m.skipped = true;
  return m;
}

transport::ScanFeedback skippedFeedbackMessage(const transport::Volume4D& skipped) {
  transport::ScanFeedback m;
  m.header = skipped.header;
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
