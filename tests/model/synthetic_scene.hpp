#pragma once
// A small seeded synthetic 4D volume for the network tests: road, a building wall, poles and
// cars (thing instances) seen at two scan offsets, with per-point learning classes, instance ids
// and per-instance normalised Gaussian objectness (as the reference target).
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include <Eigen/Core>

namespace pls4d::model::testing {

struct SyntheticScene {
  std::vector<Eigen::Vector3f> points;
  std::vector<float> t;
  std::vector<float> sensor_z;
  std::vector<std::int64_t> labels;     // learning classes
  std::vector<std::int64_t> instances;  // 0 = none
  std::vector<float> objectness;
  std::size_t size() const { return points.size(); }
};

inline SyntheticScene makeSyntheticScene(std::uint64_t seed, float spacing = 0.25f, float half = 8.0f) {
  constexpr std::int64_t kRoad = 9, kBuilding = 13, kPole = 18, kCar = 1;
  std::mt19937_64 rng(seed);
  std::normal_distribution<float> jitter(0.0f, 0.02f);
  SyntheticScene s;
  const float ground = -1.7f;  // sensor height
  std::vector<Eigen::Vector3f> centres;
  auto add = [&](float x, float y, float z, float t, std::int64_t label, std::int64_t instance) {
    s.points.emplace_back(x + jitter(rng), y + jitter(rng), z + jitter(rng));
    s.t.push_back(t);
    s.sensor_z.push_back(s.points.back().z());
    s.labels.push_back(label);
    s.instances.push_back(instance);
  };

  for (int time = 0; time < 2; ++time) {
    const float t = static_cast<float>(time);
    const float stride = time == 0 ? spacing : 2 * spacing;  // the older scan is sparser
    for (float x = -half; x < half; x += stride)
      for (float y = -half; y < half; y += stride) add(x, y, ground, t, kRoad, 0);
    for (float y = -half; y < half; y += stride)
      for (float z = ground; z < ground + 4.0f; z += stride) add(half, y, z, t, kBuilding, 0);
    for (int p = 0; p < 3; ++p)
      for (float z = ground; z < ground + 3.0f; z += stride / 2)
        for (int a = 0; a < 6; ++a)
          add(-6.0f + 5.0f * static_cast<float>(p) + 0.1f * std::cos(static_cast<float>(a)),
              -6.5f + 0.1f * std::sin(static_cast<float>(a)), z, t, kPole, 0);
    // Cars move 0.5 m along x between the two offsets.
    for (int c = 0; c < 3; ++c) {
      const float cx = -3.5f + 3.5f * static_cast<float>(c) - 0.5f * t, cy = 3.0f - 2.5f * static_cast<float>(c % 2);
      if (time == 0) centres.emplace_back(cx, cy, ground + 0.75f);
      for (float x = -2.0f; x <= 2.0f; x += stride)
        for (float y = -0.9f; y <= 0.9f; y += stride) {
          add(cx + x, cy + y, ground + 1.5f, t, kCar, c + 1);                         // roof
          if (std::abs(y) > 0.8f) {
            for (float z = 0.3f; z < 1.5f; z += stride) add(cx + x, cy + y, ground + z, t, kCar, c + 1);  // sides
          }
        }
    }
  }
  // Objectness: Gaussian (sigma 1 m) of the distance to each instance's box centre,
  // min-max normalised per instance.
  s.objectness.assign(s.size(), 0.0f);
  for (std::int64_t inst = 1; inst <= 3; ++inst) {
    Eigen::Vector3f lo = Eigen::Vector3f::Constant(1e9f), hi = -lo;
    for (std::size_t i = 0; i < s.size(); ++i)
      if (s.instances[i] == inst) lo = lo.cwiseMin(s.points[i]), hi = hi.cwiseMax(s.points[i]);
    const Eigen::Vector3f c = 0.5f * (lo + hi);
    float gmin = 1e9f, gmax = -1e9f;
    for (std::size_t i = 0; i < s.size(); ++i)
      if (s.instances[i] == inst) {
        s.objectness[i] = std::exp(-(s.points[i] - c).squaredNorm() / 2.0f);
        gmin = std::min(gmin, s.objectness[i]);
        gmax = std::max(gmax, s.objectness[i]);
      }
    for (std::size_t i = 0; i < s.size(); ++i)
      if (s.instances[i] == inst) s.objectness[i] = (s.objectness[i] - gmin) / std::max(gmax - gmin, 1e-6f);
  }
  return s;
}

}  // namespace pls4d::model::testing
