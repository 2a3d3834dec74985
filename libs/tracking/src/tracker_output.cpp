#include "tracker_output.hpp"

#include <algorithm>

#include "pls4d/core/error.hpp"
#include "pls4d/core/ids.hpp"

namespace pls4d::tracking {
namespace detail {

void validateInput(const TrackerInput& in, bool need_xyz) {
  if (in.num_points == 0) return;
  auto need = [](const void* p, const char* field) {
    if (p == nullptr) throw Error(ErrorCode::kInvalidArgument, std::string("TrackerInput.") + field, "missing (null) but required");
  };
  need(in.source_frame, "source_frame");
  need(in.source_index, "source_index");
  need(in.instance, "instance");
  need(in.semantic, "semantic");
  if (need_xyz) need(in.xyz, "xyz");
}

std::uint32_t IdAllocator::next(const std::function<bool(std::uint32_t)>& in_use) {
  for (std::uint32_t tries = 0; tries <= 0xFFFFu - first_; ++tries) {
    const std::uint32_t id = next_;
    next_ = next_ == 0xFFFFu ? first_ : next_ + 1u;
    if (!in_use(id)) return id;
  }
  throw Error(ErrorCode::kInvalidArgument, "tracker", "all instance ids " + std::to_string(first_) + "..65535 are in use");
}

void IdAllocator::restore(StateReader& r) {
  const auto next = r.get<std::uint32_t>();
  if (next < first_ || next > 0xFFFFu) StateReader::fail("next track id " + std::to_string(next) + " out of range");
  next_ = next;
}

void SequenceGuard::save(StateWriter& w) const {
  w.put<std::uint8_t>(started_ ? 1 : 0);
  w.put(sequence_);
  w.put(last_frame_);
}

void SequenceGuard::restore(StateReader& r) {
  started_ = r.get<std::uint8_t>() != 0;
  sequence_ = r.string();
  last_frame_ = r.get<FrameIndex>();
}

bool SequenceGuard::startsNewSequence(const TrackerInput& in) {
  const bool fresh = !started_ || in.sequence != sequence_;
  if (!fresh && in.current_frame <= last_frame_) {
    throw Error(ErrorCode::kInvalidArgument, "TrackerInput.current_frame",
                "frame " + std::to_string(in.current_frame) + " of sequence " + in.sequence + " does not follow frame " +
                    std::to_string(last_frame_));
  }
  started_ = true;
  sequence_ = in.sequence;
  last_frame_ = in.current_frame;
  return fresh;
}

std::vector<std::uint32_t> rawLut(const LabelConfig& labels) {
  std::vector<std::uint32_t> lut(256, kNoRaw);
  for (int c = 0; c < labels.numClasses() && c < 256; ++c) lut[static_cast<std::size_t>(c)] = labels.toRaw(c);
  return lut;
}

void writeLabels(const TrackerInput& in, const std::vector<std::uint32_t>& raw_lut, int min_output_points, TrackResult& r) {
  const std::size_t n = in.num_points;
  // Points per (scan, instance), counted by local instance id (one track per local instance):
  // dense counts over the handful of scans a volume holds.
  std::uint32_t num_local = 0;
  for (std::size_t i = 0; i < n; ++i) num_local = std::max(num_local, in.instance[i]);
  const std::size_t cols = static_cast<std::size_t>(num_local) + 1;
  std::vector<FrameIndex> frames;
  std::vector<int> counts;
  std::size_t last = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const FrameIndex f = in.source_frame[i];
    if (frames.empty() || frames[last] != f) {
      last = static_cast<std::size_t>(std::find(frames.begin(), frames.end(), f) - frames.begin());
      if (last == frames.size()) {
        frames.push_back(f);
        counts.resize(frames.size() * cols, 0);
      }
    }
    if (r.track_id[i] != 0) ++counts[last * cols + in.instance[i]];
  }
  r.label.resize(n);
  last = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (frames[last] != in.source_frame[i])
      last = static_cast<std::size_t>(std::find(frames.begin(), frames.end(), in.source_frame[i]) - frames.begin());
    const std::uint8_t cls = in.semantic[i];
    const std::uint32_t raw = raw_lut[cls];
    if (raw == kNoRaw) {
      throw Error(ErrorCode::kInvalidArgument, "TrackerInput.semantic[" + std::to_string(i) + "]",
                  "learning class " + std::to_string(cls) + " unknown to the label configuration");
    }
    std::uint32_t id = r.track_id[i];
    const bool thing = cls >= LabelConfig::kFirstThing && cls <= LabelConfig::kLastThing;
    if (!thing || (id != 0 && counts[last * cols + in.instance[i]] < min_output_points)) id = 0;
    r.label[i] = encodeLabel(raw, id);
  }
}

}  // namespace detail

std::vector<std::uint32_t> scanLabels(const TrackerInput& in, const TrackResult& r, FrameIndex frame, std::size_t scan_size,
                                      std::uint32_t fill) {
  if (r.label.size() != in.num_points) {
    throw Error(ErrorCode::kInvalidArgument, "scanLabels", "result does not belong to this input (sizes differ)");
  }
  std::vector<std::uint32_t> out(scan_size, fill);
  for (std::size_t i = 0; i < in.num_points; ++i) {
    if (in.source_frame[i] != frame) continue;
    const std::uint32_t idx = in.source_index[i];
    if (idx >= scan_size) {
      throw Error(ErrorCode::kInvalidArgument, "TrackerInput.source_index[" + std::to_string(i) + "]",
                  "index " + std::to_string(idx) + " outside scan " + std::to_string(frame) + " of " + std::to_string(scan_size) + " points");
    }
    out[idx] = r.label[i];
  }
  return out;
}

}  // namespace pls4d::tracking
