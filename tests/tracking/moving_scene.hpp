#pragma once
#include <algorithm>
#include <cstdint>
#include <map>
#include <numeric>
#include <random>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "pls4d/tracking/tracker_input.hpp"

namespace pls4d::tracking::test {

// Car-sized boxes moving at constant velocity over a ground patch; an object is visible in
// [first, last] except in its hidden ranges. Seeded.
struct MovingObject {
  Eigen::Vector3f start, velocity;  // m, m/frame
  int first = 0, last = 1 << 30;
  std::vector<std::pair<int, int>> hidden;  // inclusive frame ranges
  bool visible(int f) const {
    if (f < first || f > last) return false;
    for (const auto& [a, b] : hidden)
      if (f >= a && f <= b) return false;
    return true;
  }
};

struct Scan {
  std::vector<float> xyz;
  std::vector<std::uint32_t> gt;  // object index + 1, 0 = ground
  std::size_t size() const { return gt.size(); }
};

inline Scan makeScan(const std::vector<MovingObject>& objects, int frame, int points_per_object, std::uint32_t seed) {
  std::mt19937 rng(seed * 7919u + static_cast<std::uint32_t>(frame));
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  Scan s;
  for (std::size_t k = 0; k < objects.size(); ++k) {
    if (!objects[k].visible(frame)) continue;
    const Eigen::Vector3f c = objects[k].start + objects[k].velocity * static_cast<float>(frame);
    for (int i = 0; i < points_per_object; ++i) {
      s.xyz.insert(s.xyz.end(), {c.x() + 2.2f * u(rng), c.y() + 0.9f * u(rng), 0.8f + 0.7f * u(rng)});
      s.gt.push_back(static_cast<std::uint32_t>(k + 1));
    }
  }
  for (int i = 0; i < 300; ++i) {
    s.xyz.insert(s.xyz.end(), {60.0f * u(rng), 60.0f * u(rng), 0.05f * u(rng)});
    s.gt.push_back(0);
  }
  return s;
}

// A 4D volume as the pipeline would hand it over: the whole current scan plus a random share of
// each past scan; local instance ids are a fresh random relabelling of the objects (as a
// clustering would produce), ground is stuff (class 9), objects are cars (class 1).
struct Volume {
  std::vector<FrameIndex> source_frame;
  std::vector<std::uint32_t> source_index, instance, gt;
  std::vector<std::uint8_t> semantic;
  std::vector<float> xyz;
  TrackerInput input(const SequenceId& seq, FrameIndex frame) const {
    TrackerInput in;
    in.sequence = seq;
    in.current_frame = frame;
    in.num_points = gt.size();
    in.source_frame = source_frame.data();
    in.source_index = source_index.data();
    in.instance = instance.data();
    in.semantic = semantic.data();
    in.xyz = xyz.data();
    return in;
  }
  void add(FrameIndex f, std::uint32_t idx, std::uint32_t gt_id, const float* p) {
    source_frame.push_back(f);
    source_index.push_back(idx);
    gt.push_back(gt_id);
    semantic.push_back(gt_id ? 1 : 9);
    xyz.insert(xyz.end(), p, p + 3);
  }
};

inline Volume makeVolume(const std::vector<Scan>& scans, int frame, int tau, double past_share, std::uint32_t seed) {
  std::mt19937 rng(seed * 104729u + static_cast<std::uint32_t>(frame));
  std::bernoulli_distribution keep(past_share);
  Volume v;
  for (int f = std::max(0, frame - tau + 1); f <= frame; ++f) {
    const Scan& s = scans[static_cast<std::size_t>(f)];
    for (std::size_t i = 0; i < s.size(); ++i)
      if (f == frame || keep(rng)) v.add(static_cast<FrameIndex>(f), static_cast<std::uint32_t>(i), s.gt[i], &s.xyz[3 * i]);
  }
  std::vector<std::uint32_t> ids(64);
  std::iota(ids.begin(), ids.end(), 1u);
  std::shuffle(ids.begin(), ids.end(), rng);
  v.instance.resize(v.gt.size());
  for (std::size_t i = 0; i < v.gt.size(); ++i) v.instance[i] = v.gt[i] ? ids[v.gt[i] - 1] : 0;
  return v;
}

// Track id of each object's current-scan points (0 when absent); fails if an object's points
// carry more than one id.
// With skip_unassigned, points without a track (a clustering's leftovers) are ignored.
inline std::map<std::uint32_t, std::uint32_t> currentIds(const Volume& v, const TrackResult& r, FrameIndex frame, bool* consistent,
                                                         bool skip_unassigned = false) {
  std::map<std::uint32_t, std::uint32_t> ids;
  for (std::size_t i = 0; i < v.gt.size(); ++i) {
    if (v.source_frame[i] != frame || v.gt[i] == 0) continue;
    if (skip_unassigned && r.track_id[i] == 0) continue;
    auto [it, inserted] = ids.emplace(v.gt[i], r.track_id[i]);
    if (!inserted && it->second != r.track_id[i]) *consistent = false;
  }
  return ids;
}

}  // namespace pls4d::tracking::test
