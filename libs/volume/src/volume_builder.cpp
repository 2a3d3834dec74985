#include "pls4d/volume/volume_builder.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <spdlog/spdlog.h>

#include "pls4d/core/error.hpp"
#include "pls4d/core/label_config.hpp"
#include "pls4d/volume/sensor_height.hpp"
#include "pls4d/volume/weighted_sampling.hpp"

namespace pls4d::volume {
namespace {

bool isThing(std::uint8_t learning) {
  return learning >= LabelConfig::kFirstThing && learning <= LabelConfig::kLastThing;
}

std::string frameWhere(const alignment::AlignedScan& s) {
  return "volume: sequence " + s.id.sequence + " frame " + std::to_string(s.id.frame);
}

// Splits `total` into integers proportional to `shares` that sum exactly to `total`
// (largest remainder; ties go to the earlier entry, i.e. the nearer scan).
std::vector<std::size_t> apportion(std::size_t total, const std::vector<double>& shares) {
  const double sum = std::accumulate(shares.begin(), shares.end(), 0.0);
  std::vector<std::size_t> out(shares.size(), 0);
  if (sum <= 0.0) return out;
  std::vector<std::pair<double, std::size_t>> rest;
  std::size_t given = 0;
  for (std::size_t i = 0; i < shares.size(); ++i) {
    const double exact = static_cast<double>(total) * shares[i] / sum;
    out[i] = static_cast<std::size_t>(std::floor(exact));
    given += out[i];
    rest.emplace_back(exact - std::floor(exact), i);
  }
  std::stable_sort(rest.begin(), rest.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  for (std::size_t j = 0; given < total && j < rest.size(); ++j, ++given) ++out[rest[j].second];
  return out;
}

void checkWindow(const std::vector<WindowScan>& window, int tau) {
  if (window.empty()) throw Error(ErrorCode::kInvalidArgument, "volume", "empty window");
  if (window.size() > static_cast<std::size_t>(tau)) {
    throw Error(ErrorCode::kInvalidArgument, "volume",
                std::to_string(window.size()) + " scans for tau " + std::to_string(tau));
  }
  for (std::size_t o = 0; o < window.size(); ++o) {
    if (window[o].scan == nullptr) {
      throw Error(ErrorCode::kInvalidArgument, "volume", "null scan at offset " + std::to_string(o));
    }
    const auto& s = *window[o].scan;
    const std::string where = frameWhere(s);
    if (s.id.sequence != window[0].scan->id.sequence) {
      throw Error(ErrorCode::kMismatch, where, "scan of another sequence than the current " + window[0].scan->id.sequence);
    }
    if (window[o].labels != nullptr && window[o].labels->size() != s.size()) {
      throw Error(ErrorCode::kMismatch, where + ": labels",
                  std::to_string(window[o].labels->size()) + " labels for " + std::to_string(s.size()) + " points");
    }
    if (o == 0) continue;
    const ScanPredictions* p = window[o].predictions;
    if (p == nullptr) throw Error(ErrorCode::kMismatch, where, "past scan without predictions");
    if (p->objectness.size() != s.size() || p->learning_class.size() != s.size()) {
      throw Error(ErrorCode::kMismatch, where + ": predictions",
                  std::to_string(p->objectness.size()) + " objectness / " + std::to_string(p->learning_class.size()) +
                      " classes for " + std::to_string(s.size()) + " points");
    }
    for (std::size_t i = 0; i < p->objectness.size(); ++i) {
      const float c = p->objectness[i];
      if (!(c >= 0.0f && c <= 1.0f)) {
        throw Error(ErrorCode::kInvalidArgument, where + ": predictions.objectness",
                    "point " + std::to_string(i) + " has objectness " + std::to_string(c) + " outside [0, 1]");
      }
    }
  }
}

}  // namespace

VolumeBuilder::VolumeBuilder(VolumeOptions options) : options_(options) { validate(options_, "VolumeOptions"); }

std::vector<std::size_t> VolumeBuilder::pastCounts(const std::vector<std::size_t>& candidates,
                                                   const std::vector<std::size_t>& base) const {
  const std::size_t m = candidates.size();
  if (base.size() != m) throw Error(ErrorCode::kInvalidArgument, "pastCounts", "candidates and base differ in size");
  const std::size_t total = std::accumulate(base.begin(), base.end(), std::size_t{0});
  std::vector<std::size_t> counts(m, 0);
  switch (options_.strategy) {
    case Strategy::kThing: return counts;
    case Strategy::kImportance: counts = base; break;
    case Strategy::kDecay: {
      // Supplementary Eq. (A): n_i = e^i / sum_j e^j, i = 1..m with i = m the nearest scan
      // (offset 1). Same total as importance sampling, so the memory matches its column.
      std::vector<double> shares(m);
      for (std::size_t o = 1; o <= m; ++o) shares[o - 1] = std::exp(static_cast<double>(m + 1 - o));
      counts = apportion(total, shares);
      break;
    }
    case Strategy::kStride: {
      // Offsets 1, 3, 5, ... share the importance total equally (the paper lists the same
      // memory for both), the even offsets are skipped.
      std::vector<double> shares(m, 0.0);
      for (std::size_t o = 1; o <= m; o += 2) shares[o - 1] = 1.0;
      counts = apportion(total, shares);
      break;
    }
  }
  for (std::size_t i = 0; i < m; ++i) counts[i] = std::min(counts[i], candidates[i]);
  return counts;
}

std::vector<std::vector<std::uint32_t>> VolumeBuilder::candidates(const std::vector<WindowScan>& window) const {
  const alignment::AlignedScan& cur = *window[0].scan;
  const std::size_t m = window.size() - 1;
  // Past candidates: points within radius of the current sensor (reference: 51 m).
  const Eigen::Vector3d centre = cur.sensorPosition();
  const double r2 = options_.radius * options_.radius;
  std::vector<std::vector<std::uint32_t>> cand(m);
  for (std::size_t o = 1; o <= m; ++o) {
    const auto& s = *window[o].scan;
    auto& c = cand[o - 1];
    c.reserve(s.size());
    for (std::size_t i = 0; i < s.size(); ++i) {
      const float* p = s.world_points.data() + i * PointCloud::kStride;
      const double dx = p[0] - centre.x(), dy = p[1] - centre.y(), dz = p[2] - centre.z();
      if (!(dx * dx + dy * dy + dz * dz <= r2)) continue;  // also drops invalid (NaN) points
      c.push_back(static_cast<std::uint32_t>(i));
    }
  }
  return cand;
}

std::vector<std::size_t> VolumeBuilder::countsFor(const std::vector<WindowScan>& window,
                                                  const std::vector<std::vector<std::uint32_t>>& cand) const {
  std::vector<std::size_t> num_cand(cand.size()), base(cand.size());
  for (std::size_t o = 0; o < cand.size(); ++o) {
    num_cand[o] = cand[o].size();
    if (options_.mode == Mode::kTraining) {  // as many as the scan has (ground-truth) things
      const auto& cls = window[o + 1].predictions->learning_class;
      for (std::uint32_t i : cand[o]) base[o] += isThing(cls[i]) ? 1 : 0;
    } else {
      base[o] = static_cast<std::size_t>(std::llround(options_.ratio * static_cast<double>(cand[o].size())));
    }
  }
  return pastCounts(num_cand, base);
}

std::vector<std::uint32_t> VolumeBuilder::samplePast(const WindowScan& past, const std::vector<std::uint32_t>& cand,
                                                     std::size_t count) const {
  if (count == 0) return {};
  const auto& s = *past.scan;
  const auto& obj = past.predictions->objectness;
  // Weights over all raw points (0 outside the radius, never drawn since the count is
  // capped at the candidates), so each raw point's key depends only on seed and frame.
  std::vector<float> w(s.size(), 0.0f);
  for (std::uint32_t i : cand) w[i] = obj[i] + static_cast<float>(options_.offset);
  SplitMix64 rng(mixSeed(options_.seed, s.id.frame));
  return weightedSampleWithoutReplacement(w, count, rng);
}

std::optional<PreparedVolume> VolumeBuilder::prepare(const std::vector<WindowScan>& window) const {
  // Training counts things by the predictions of every scan, and the thing strategy draws from
  // all past scans at once: neither can be split.
  if (options_.mode == Mode::kTraining || options_.strategy == Strategy::kThing || window.size() < 2 ||
      window.size() > static_cast<std::size_t>(options_.tau))
    return std::nullopt;
  for (std::size_t o = 0; o < window.size(); ++o) {
    if (window[o].scan == nullptr || (o >= 2 && window[o].predictions == nullptr)) return std::nullopt;
  }
  PreparedVolume p;
  p.current = window[0].scan->id;
  for (const auto& w : window) p.frames.push_back(w.scan->id.frame);
  p.candidates = candidates(window);
  p.counts = countsFor(window, p.candidates);  // inference mode: geometry only
  p.chosen.resize(window.size() - 1);
  for (std::size_t o = 2; o < window.size(); ++o) {
    const auto& pred = *window[o].predictions;
    // Mis-sized predictions are build()'s error to report, with the frame named.
    if (pred.objectness.size() != window[o].scan->size()) return std::nullopt;
    p.chosen[o - 1] = samplePast(window[o], p.candidates[o - 1], p.counts[o - 1]);
  }
  return p;
}

Volume VolumeBuilder::build(const std::vector<WindowScan>& window, const PreparedVolume* prepared) const {
  checkWindow(window, options_.tau);
  const alignment::AlignedScan& cur = *window[0].scan;
  const std::size_t m = window.size() - 1;
  const bool with_labels =
      std::all_of(window.begin(), window.end(), [](const WindowScan& w) { return w.labels != nullptr; });
  if (prepared != nullptr) {
    bool same = prepared->current == cur.id && prepared->frames.size() == window.size();
    for (std::size_t o = 0; same && o < window.size(); ++o) same = prepared->frames[o] == window[o].scan->id.frame;
    if (!same) {
      throw Error(ErrorCode::kMismatch, frameWhere(cur), "prepared for another window (frame " +
                                                             std::to_string(prepared->current.frame) + ")");
    }
  }

  // Chosen raw indices per past offset (increasing order).
  std::vector<std::vector<std::uint32_t>> chosen(m);
  if (prepared != nullptr) {  // all but the newest past scan are drawn already
    chosen = prepared->chosen;
    if (m >= 1) chosen[0] = samplePast(window[1], prepared->candidates[0], prepared->counts[0]);
  } else if (options_.strategy == Strategy::kThing) {
    const auto cand = candidates(window);
    std::vector<std::pair<std::uint32_t, std::uint32_t>> things;  // (offset, raw index)
    for (std::size_t o = 1; o <= m; ++o) {
      const auto& cls = window[o].predictions->learning_class;
      for (std::uint32_t i : cand[o - 1]) {
        if (isThing(cls[i])) things.emplace_back(static_cast<std::uint32_t>(o), i);
      }
    }
    SplitMix64 rng(mixSeed(options_.seed, cur.id.frame));
    for (std::uint32_t j : uniformSampleWithoutReplacement(things.size(), options_.thing_budget, rng)) {
      chosen[things[j].first - 1].push_back(things[j].second);
    }
  } else {
    const auto cand = candidates(window);
    const std::vector<std::size_t> counts = countsFor(window, cand);
    for (std::size_t o = 1; o <= m; ++o) {
      chosen[o - 1] = samplePast(window[o], cand[o - 1], counts[o - 1]);
    }
  }

  Volume v;
  v.sequence = cur.id.sequence;
  std::size_t total = cur.size();
  for (const auto& c : chosen) total += c.size();
  v.xyz.reserve(total * 3);
  v.t.reserve(total);
  v.remission.reserve(total);
  v.source_frame.reserve(total);
  v.source_index.reserve(total);
  if (with_labels) v.labels.reserve(total);

  auto append = [&](const WindowScan& w, std::size_t o, std::uint32_t i) {
    const alignment::AlignedScan& s = *w.scan;
    const float* p = s.world_points.data() + static_cast<std::size_t>(i) * PointCloud::kStride;
    v.xyz.insert(v.xyz.end(), p, p + 3);
    v.t.push_back(static_cast<float>(o));
    v.remission.push_back(remissionCode(p[3]));
    v.source_frame.push_back(s.id.frame);
    v.source_index.push_back(i);
    if (with_labels) v.labels.push_back((*w.labels)[i]);
  };

  v.scan_begin.push_back(0);
  v.frames.push_back(cur.id.frame);
  v.current_scan_size = cur.size();
  for (std::uint32_t i = 0; i < cur.size(); ++i) {
    if (cur.valid(i)) append(window[0], 0, i);
  }
  v.scan_begin.push_back(v.size());
  for (std::size_t o = 1; o <= m; ++o) {
    v.frames.push_back(window[o].scan->id.frame);
    if (options_.strategy == Strategy::kStride && o % 2 == 0) v.skipped_offsets.push_back(static_cast<int>(o));
    for (std::uint32_t i : chosen[o - 1]) append(window[o], o, i);
    v.scan_begin.push_back(v.size());
  }
  // The current scan's points too are measured from the pose: the volume message then carries
  // the pose instead of a feature per point.
  v.sensor_pose = cur.pose_in_origin;
  v.z_sensor = sensorHeights(v.xyz, v.sensor_pose);
  spdlog::debug("volume: frame {} strategy {} with {} past scans: {} points ({} current)", cur.id.frame,
                toString(options_.strategy), m, v.size(), cur.size());
  return v;
}

}  // namespace pls4d::volume
