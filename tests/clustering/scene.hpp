#pragma once
#include <cstdint>
#include <random>
#include <vector>

#include "pls4d/clustering/oracle_outputs.hpp"

namespace pls4d::clustering::test {

// A seeded static scene: `objects` car-sized boxes (thing class 1) on a grid 8 m apart over
// scattered ground points (stuff class 9), spread over `scans` time offsets.
struct Scene {
  std::vector<float> xyz, time;
  std::vector<std::uint8_t> semantic;
  std::vector<std::uint32_t> gt;  // 0 = ground
  std::size_t size() const { return time.size(); }
};

inline Scene makeScene(int objects, int points_per_object, int ground_points, int scans, std::uint32_t seed) {
  Scene s;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  auto add = [&](float x, float y, float z, float t, std::uint8_t c, std::uint32_t id) {
    s.xyz.insert(s.xyz.end(), {x, y, z});
    s.time.push_back(t);
    s.semantic.push_back(c);
    s.gt.push_back(id);
  };
  for (int k = 0; k < objects; ++k) {
    const float cx = 8.0f * static_cast<float>(k % 10), cy = 8.0f * static_cast<float>(k / 10);
    for (int i = 0; i < points_per_object; ++i) {
      add(cx + 2.2f * u(rng), cy + 0.9f * u(rng), 0.8f + 0.7f * u(rng), static_cast<float>(i % scans), 1,
          static_cast<std::uint32_t>(k + 1));
    }
  }
  for (int i = 0; i < ground_points; ++i) {
    add(40.0f + 45.0f * u(rng), 20.0f + 25.0f * u(rng), 0.05f * u(rng), static_cast<float>(i % scans), 9, 0);
  }
  return s;
}

}  // namespace pls4d::clustering::test
