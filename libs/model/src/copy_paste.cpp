#include "pls4d/model/copy_paste.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <unordered_map>

#include <Eigen/Geometry>

#include "pls4d/core/ids.hpp"

namespace pls4d::model {
namespace {

bool isGround(const LabelConfig& classes, int learning) {
  if (learning <= 0 || learning == LabelConfig::kUnknown) return false;
  const auto& name = classes.className(learning);
  return name == "road" || name == "parking" || name == "sidewalk" || name == "other-ground" || name == "terrain";
}

// (azimuth, elevation) bin of a point seen from `sensor`, and its range.
struct Ray {
  std::int64_t bin;
  float range;
};
Ray ray(const Eigen::Vector3f& p, const Eigen::Vector3f& sensor, const CopyPasteOptions& o) {
  const Eigen::Vector3f d = p - sensor;
  const float range = d.norm();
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

// World points of one placement of `s`, or empty when it fails the ground and collision checks
// (against the scene and the boxes of instances pasted before it, to which its box is added).
std::vector<Eigen::Vector3f> place(const InstanceSample& s, const VolumePoints& v, const std::vector<std::size_t>& current,
                                   const Eigen::Vector3f& sensor, const LabelConfig& classes, std::vector<Box>& placed,
                                   std::mt19937_64& rng) {
  const float yaw = std::uniform_real_distribution<float>(0.0f, 6.2831853f)(rng);
  const Eigen::Matrix3f r = Eigen::AngleAxisf(yaw, Eigen::Vector3f::UnitZ()).toRotationMatrix();
  std::vector<Eigen::Vector3f> w(s.points.size());
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(1e30f), hi = -lo;
  for (std::size_t i = 0; i < w.size(); ++i) {
    w[i] = sensor + r * s.points[i];
    lo = lo.cwiseMin(w[i]);
    hi = hi.cwiseMax(w[i]);
  }
  for (const auto& b : placed)
    if (Box{lo, hi}.overlaps(b)) return {};
  constexpr float kApron = 0.5f;  // m around the footprint where the ground is looked for
  std::vector<float> ground;
  for (const auto i : current) {
    const Eigen::Map<const Eigen::Vector3f> p(&v.xyz[3 * i]);
    if (p.x() < lo.x() - kApron || p.x() > hi.x() + kApron || p.y() < lo.y() - kApron || p.y() > hi.y() + kApron)
      continue;
    const int c = classes.toLearning(semanticOf(v.labels[i]));
    const bool inside = p.x() >= lo.x() && p.x() <= hi.x() && p.y() >= lo.y() && p.y() <= hi.y();
    if (isGround(classes, c)) {
      ground.push_back(p.z());
    } else if (inside && c > 0 && c != LabelConfig::kUnknown && p.z() > lo.z() + 0.3f && p.z() < hi.z()) {
      return {};  // something stands where the instance would
    }
  }
  if (ground.size() < 5) return {};
  std::nth_element(ground.begin(), ground.begin() + ground.size() / 2, ground.end());
  const float dz = ground[ground.size() / 2] - lo.z();
  if (std::abs(dz) > 0.5f) return {};  // a kerb, a slope or a hole: the instance would float or sink
  for (auto& p : w) p.z() += dz;
  placed.push_back({lo + Eigen::Vector3f(0, 0, dz), hi + Eigen::Vector3f(0, 0, dz)});
  return w;
}

}  // namespace

void InstanceBank::addScan(const float* xyz, std::size_t stride, std::size_t n, const std::uint32_t* labels,
                           const float* objectness, const Eigen::Vector3f& sensor, const LabelConfig& classes,
                           const CopyPasteOptions& options) {
  std::map<std::uint32_t, InstanceSample> by_label;  // ordered: the bank is the same on every run
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t raw = labels[i];
    if (instanceOf(raw) == 0 || !classes.isThing(classes.toLearning(semanticOf(raw)))) continue;
    const Eigen::Map<const Eigen::Vector3f> p(xyz + i * stride);
    if (!p.allFinite()) continue;
    auto& s = by_label[raw];
    s.semantic = semanticOf(raw);
    s.points.push_back(p - sensor);
    s.objectness.push_back(objectness[i]);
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
  // Offset of each point, and the current scan's points (placement looks at those).
  std::vector<std::size_t> current;
  for (std::size_t i = 0; i < v.size(); ++i)
    if (v.features[3 * i + 1] == 0.0f) current.push_back(i);
  std::vector<bool> removed(v.size(), false);
  VolumePoints added;
  std::vector<Box> placed;
  int pasted = 0;
  for (int k = 0; k < wanted; ++k) {
    const auto& s = bank[std::uniform_int_distribution<std::size_t>(0, bank.size() - 1)(rng)];
    std::vector<Eigen::Vector3f> w;
    for (int a = 0; a < o.attempts && w.empty(); ++a) w = place(s, v, current, sensors.positions[0], classes, placed, rng);
    if (w.empty()) continue;
    const std::uint32_t raw = s.semantic | (static_cast<std::uint32_t>(0xF000 + pasted) << 16);
    for (std::size_t t = 0; t < sensors.positions.size(); ++t) {
      const Eigen::Vector3f& sensor = sensors.positions[t];
      // The instance's bins from this scan's sensor, and the nearest scene return in each.
      std::unordered_map<std::int64_t, float> scene_min, object_min;
      std::vector<Ray> rays(w.size());
      for (std::size_t j = 0; j < w.size(); ++j) {
        rays[j] = ray(w[j], sensor, o);
        scene_min.emplace(rays[j].bin, 1e30f);
      }
      std::vector<std::pair<std::size_t, Ray>> scene;  // this scan's points in those bins
      for (std::size_t i = 0; i < v.size(); ++i) {
        if (removed[i] || v.features[3 * i + 1] != static_cast<float>(t)) continue;
        const Ray r = ray(Eigen::Map<const Eigen::Vector3f>(&v.xyz[3 * i]), sensor, o);
        const auto it = scene_min.find(r.bin);
        if (it == scene_min.end()) continue;
        it->second = std::min(it->second, r.range);
        scene.emplace_back(i, r);
      }
      // A pasted return behind a scene return is hidden by it...
      for (std::size_t j = 0; j < w.size(); ++j) {
        if (rays[j].range > scene_min[rays[j].bin] + o.occlusion_margin) continue;
        auto& m = object_min.emplace(rays[j].bin, 1e30f).first->second;
        m = std::min(m, rays[j].range);
        added.xyz.insert(added.xyz.end(), {w[j].x(), w[j].y(), w[j].z()});
        added.features.insert(added.features.end(), {sensors.z_axis.dot(w[j] - sensors.positions[0]),
                                                     static_cast<float>(t), s.objectness[j]});
        added.labels.push_back(raw);
      }
      // ...and a scene return behind the pasted instance is gone.
      for (const auto& [i, r] : scene) {
        const auto it = object_min.find(r.bin);
        if (it != object_min.end() && r.range > it->second + o.occlusion_margin) removed[i] = true;
      }
    }
    ++pasted;
  }
  if (pasted == 0) return 0;
  VolumePoints out;
  out.xyz.reserve(v.xyz.size() + added.xyz.size());
  out.features.reserve(v.features.size() + added.features.size());
  out.labels.reserve(v.labels.size() + added.labels.size());
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (removed[i]) continue;
    out.xyz.insert(out.xyz.end(), v.xyz.begin() + 3 * i, v.xyz.begin() + 3 * i + 3);
    out.features.insert(out.features.end(), v.features.begin() + 3 * i, v.features.begin() + 3 * i + 3);
    out.labels.push_back(v.labels[i]);
  }
  out.xyz.insert(out.xyz.end(), added.xyz.begin(), added.xyz.end());
  out.features.insert(out.features.end(), added.features.begin(), added.features.end());
  out.labels.insert(out.labels.end(), added.labels.begin(), added.labels.end());
  v = std::move(out);
  return pasted;
}

}  // namespace pls4d::model
