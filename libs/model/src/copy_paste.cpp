#include "pls4d/model/copy_paste.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <unordered_map>

#include <Eigen/Geometry>

#include "pls4d/core/error.hpp"
#include "pls4d/core/ids.hpp"
#include "pls4d/volume/volume.hpp"

namespace pls4d::model {
namespace {

// Per learning class (0..255): 1 ground, 2 other labelled, 0 unlabelled.
std::array<std::uint8_t, 256> classKinds(const LabelConfig& classes) {
  std::array<std::uint8_t, 256> kind{};
  for (int c = 1; c < classes.numClasses(); ++c) {
    const auto& name = classes.className(c);
    const bool ground = name == "road" || name == "parking" || name == "sidewalk" || name == "other-ground" ||
                        name == "terrain";
    kind[static_cast<std::size_t>(c)] = ground ? 1 : 2;
  }
  return kind;
}

// (azimuth, elevation) bin of a direction, and its range.
struct Ray {
  std::int64_t bin;
  float range;
};
Ray ray(const Eigen::Vector3f& d, float range, const CopyPasteOptions& o) {
  const float azimuth = std::atan2(d.y(), d.x());
  const float elevation = std::asin(std::clamp(d.z() / std::max(range, 1e-6f), -1.0f, 1.0f));
  // Both bins are within +-(pi / bin) < 10^6 of 0 for any bin above 4 microradians.
  const auto a = static_cast<std::int64_t>(std::floor(azimuth / o.azimuth_bin)) + 1000000;
  const auto e = static_cast<std::int64_t>(std::floor(elevation / o.elevation_bin)) + 1000000;
  return {a * 2000000 + e, range};
}

struct Box {
  Eigen::Vector3f lo, hi;
  bool overlaps(const Box& b) const { return (lo.array() <= b.hi.array()).all() && (b.lo.array() <= hi.array()).all(); }
};

// The volume while instances are pasted into it: pasted points are appended, hidden ones flagged.
struct Scene {
  VolumePoints& v;
  std::vector<bool> removed;
  std::vector<std::vector<std::size_t>> by_offset;  // point indices of each scan offset
  std::array<std::uint8_t, 256> kind;     // by learning class (classKinds)
  const std::vector<std::uint8_t>* lut;  // raw semantic id -> learning class
  std::uint8_t kindOf(std::size_t i) const { return kind[(*lut)[semanticOf(v.labels[i])]]; }
};

// World points of one placement of `s`, or empty when it fails the ground and collision checks
// (against the current scan, pasted instances included, and their boxes, to which its box is added).
std::vector<Eigen::Vector3f> place(const InstanceSample& s, const Scene& scene, const VolumeSensors& sensors,
                                   std::vector<Box>& placed, std::mt19937_64& rng) {
  const float yaw = std::uniform_real_distribution<float>(0.0f, 6.2831853f)(rng);
  const Eigen::Matrix3f r = sensors.current_rotation * Eigen::AngleAxisf(yaw, Eigen::Vector3f::UnitZ()).toRotationMatrix();
  std::vector<Eigen::Vector3f> w(s.points.size());
  Box box{Eigen::Vector3f::Constant(1e30f), Eigen::Vector3f::Constant(-1e30f)};
  for (std::size_t i = 0; i < w.size(); ++i) {
    w[i] = sensors.positions[0] + r * s.points[i];
    box.lo = box.lo.cwiseMin(w[i]);
    box.hi = box.hi.cwiseMax(w[i]);
  }
  // Ground under the footprint and an apron around it; the instance's lowest point goes onto it.
  constexpr float kApron = 0.5f;
  const auto& v = scene.v;
  std::vector<float> ground;
  for (const auto i : scene.by_offset[0]) {
    if (scene.removed[i] || scene.kindOf(i) != 1) continue;
    const float* p = &v.xyz[3 * i];
    if (p[0] >= box.lo.x() - kApron && p[0] <= box.hi.x() + kApron && p[1] >= box.lo.y() - kApron &&
        p[1] <= box.hi.y() + kApron)
      ground.push_back(p[2]);
  }
  if (ground.size() < 5) return {};
  std::nth_element(ground.begin(), ground.begin() + ground.size() / 2, ground.end());
  const float dz = ground[ground.size() / 2] - box.lo.z();
  if (std::abs(dz) > 0.5f) return {};  // a kerb, a slope or a hole: the instance would float or sink
  for (auto& p : w) p.z() += dz;
  box.lo.z() += dz;
  box.hi.z() += dz;
  // Nothing else may stand in its box, padded: a car side seen face-on is a thin box.
  constexpr float kPad = 0.2f;
  const Box padded{box.lo - Eigen::Vector3f(kPad, kPad, -0.3f), box.hi + Eigen::Vector3f(kPad, kPad, 0.0f)};
  for (const auto& b : placed)
    if (padded.overlaps(b)) return {};
  for (const auto i : scene.by_offset[0]) {
    if (scene.removed[i] || scene.kindOf(i) != 2) continue;
    const Eigen::Map<const Eigen::Vector3f> p(&v.xyz[3 * i]);
    if ((p.array() >= padded.lo.array()).all() && (p.array() <= padded.hi.array()).all()) return {};
  }
  placed.push_back(padded);
  return w;
}

}  // namespace

void InstanceBank::addScan(const float* xyz, std::size_t stride, std::size_t n, const std::uint32_t* labels,
                           const float* objectness, const Eigen::Matrix3f& sensor_rotation,
                           const Eigen::Vector3f& sensor_position, const LabelConfig& classes,
                           const CopyPasteOptions& options) {
  std::map<std::uint32_t, InstanceSample> by_label;  // ordered: the bank is the same on every run
  const Eigen::Matrix3f to_sensor = sensor_rotation.transpose();
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t raw = labels[i];
    if (instanceOf(raw) == 0 || !classes.isThing(classes.toLearning(semanticOf(raw)))) continue;
    const Eigen::Map<const Eigen::Vector3f> p(xyz + i * stride);
    if (!p.allFinite()) continue;
    auto& s = by_label[raw];
    s.semantic = semanticOf(raw);
    s.points.push_back(to_sensor * (p - sensor_position));
    s.objectness.push_back(objectness[i]);
    s.remission.push_back(stride >= 4 ? volume::remissionValue(volume::remissionCode(xyz[i * stride + 3])) : 0.0f);
  }
  for (auto& [raw, s] : by_label) {
    if (static_cast<int>(s.points.size()) < options.min_points) continue;
    Eigen::Vector3f centre = Eigen::Vector3f::Zero();
    for (const auto& p : s.points) centre += p;
    centre /= static_cast<float>(s.points.size());
    if (centre.head<2>().norm() > options.max_range) continue;
    samples_.push_back(std::move(s));
  }
}

int pasteInstances(VolumePoints& v, const VolumeSensors& sensors, const InstanceBank& bank, const LabelConfig& classes,
                   const CopyPasteOptions& o, int wanted, std::mt19937_64& rng) {
  if (wanted <= 0 || bank.size() == 0 || sensors.positions.empty()) return 0;
  if (!v.origin.empty() && v.origin.size() != v.size())
    throw Error(ErrorCode::kInvalidArgument, "VolumePoints.origin",
                std::to_string(v.origin.size()) + " values for " + std::to_string(v.size()) + " points");
  Scene scene{v, std::vector<bool>(v.size(), false), std::vector<std::vector<std::size_t>>(sensors.positions.size()),
              classKinds(classes), &classes.learningLut()};
  for (std::size_t i = 0; i < v.size(); ++i) {
    const auto t = static_cast<std::size_t>(v.features[VolumePoints::kFeatures * i + 1]);
    if (t < scene.by_offset.size()) scene.by_offset[t].push_back(i);
  }
  std::vector<Box> placed;
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  int pasted = 0;
  for (int k = 0; k < wanted; ++k) {
    const auto& s = bank[std::uniform_int_distribution<std::size_t>(0, bank.size() - 1)(rng)];
    std::vector<Eigen::Vector3f> w;
    for (int a = 0; a < o.attempts && w.empty(); ++a) w = place(s, scene, sensors, placed, rng);
    if (w.empty()) continue;
    const std::uint32_t raw = s.semantic | (static_cast<std::uint32_t>(0xF000 + pasted) << 16);
    const Eigen::Vector3f z_axis = sensors.current_rotation.col(2);
    for (std::size_t t = 0; t < sensors.positions.size(); ++t) {
      const Eigen::Vector3f& sensor = sensors.positions[t];
      const float keep = t < sensors.thing_keep_rate.size() ? sensors.thing_keep_rate[t] : 1.0f;
      // This scan's view of the instance: its points as the volume sampled that scan, their rays,
      // and the wedge of directions they span (scene points outside it need no ray).
      std::vector<std::size_t> mine;
      for (std::size_t j = 0; j < w.size(); ++j)
        if (t == 0 || unit(rng) < keep) mine.push_back(j);
      if (mine.empty()) continue;
      Eigen::Vector2f axis = Eigen::Vector2f::Zero();
      for (const auto j : mine) axis += (w[j] - sensor).head<2>().normalized();
      axis.normalize();
      float cos_half = 1.0f;
      for (const auto j : mine) cos_half = std::min(cos_half, axis.dot((w[j] - sensor).head<2>().normalized()));
      cos_half = std::cos(std::min(3.1415927f, std::acos(std::clamp(cos_half, -1.0f, 1.0f)) + 2.0f * o.azimuth_bin));
      std::unordered_map<std::int64_t, float> scene_min, object_min;
      std::vector<Ray> rays(mine.size());
      for (std::size_t m = 0; m < mine.size(); ++m) {
        const Eigen::Vector3f d = w[mine[m]] - sensor;
        rays[m] = ray(d, d.norm(), o);
        scene_min.emplace(rays[m].bin, 1e30f);
      }
      std::vector<std::pair<std::size_t, Ray>> behind;  // this scan's points in the instance's bins
      for (const auto i : scene.by_offset[t]) {
        if (scene.removed[i]) continue;
        const Eigen::Vector3f d = Eigen::Map<const Eigen::Vector3f>(&v.xyz[3 * i]) - sensor;
        const float horizontal = d.head<2>().norm();
        if (axis.dot(d.head<2>()) < cos_half * horizontal) continue;
        const Ray r = ray(d, d.norm(), o);
        const auto it = scene_min.find(r.bin);
        if (it == scene_min.end()) continue;
        it->second = std::min(it->second, r.range);
        behind.emplace_back(i, r);
      }
      // A pasted return behind a scene return is hidden by it...
      for (std::size_t m = 0; m < mine.size(); ++m) {
        if (rays[m].range > scene_min[rays[m].bin] + o.occlusion_margin) continue;
        auto& nearest = object_min.emplace(rays[m].bin, 1e30f).first->second;
        nearest = std::min(nearest, rays[m].range);
        const Eigen::Vector3f& p = w[mine[m]];
        scene.by_offset[t].push_back(v.size());
        scene.removed.push_back(false);
        v.xyz.insert(v.xyz.end(), {p.x(), p.y(), p.z()});
        v.features.insert(v.features.end(),
                          {z_axis.dot(p - sensors.positions[0]), static_cast<float>(t), s.objectness[mine[m]],
                           s.remission[mine[m]]});
        v.labels.push_back(raw);
        if (!v.origin.empty()) v.origin.push_back(VolumePoints::kPasted);
      }
      // ...and a scene return (an earlier pasted one too) behind the pasted instance is gone.
      for (const auto& [i, r] : behind) {
        const auto it = object_min.find(r.bin);
        if (it != object_min.end() && r.range > it->second + o.occlusion_margin) scene.removed[i] = true;
      }
    }
    ++pasted;
  }
  if (std::none_of(scene.removed.begin(), scene.removed.end(), [](bool b) { return b; })) return pasted;
  std::size_t kept = 0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (scene.removed[i]) continue;
    if (kept != i) {
      std::copy_n(v.xyz.begin() + 3 * i, 3, v.xyz.begin() + 3 * kept);
      constexpr auto f = VolumePoints::kFeatures;
      std::copy_n(v.features.begin() + static_cast<std::ptrdiff_t>(f * i), f,
                  v.features.begin() + static_cast<std::ptrdiff_t>(f * kept));
      v.labels[kept] = v.labels[i];
      if (!v.origin.empty()) v.origin[kept] = v.origin[i];
    }
    ++kept;
  }
  v.xyz.resize(3 * kept);
  v.features.resize(VolumePoints::kFeatures * kept);
  v.labels.resize(kept);
  if (!v.origin.empty()) v.origin.resize(kept);
  return pasted;
}

}  // namespace pls4d::model
