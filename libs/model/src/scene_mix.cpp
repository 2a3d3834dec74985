#include "pls4d/model/scene_mix.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "pls4d/core/error.hpp"

namespace pls4d::model {
namespace {
constexpr float kTwoPi = 6.28318530717958647692f;
}  // namespace

bool AzimuthSector::contains(float azimuth) const {
  // Offset from the sector's start, in [0, 2 pi).
  float d = std::fmod(azimuth - begin, kTwoPi);
  if (d < 0.0f) d += kTwoPi;
  return d < width;
}

AzimuthSector randomSector(float min_width, float max_width, std::mt19937_64& rng) {
  AzimuthSector s;
  s.begin = std::uniform_real_distribution<float>(-kTwoPi / 2, kTwoPi / 2)(rng);
  s.width = std::uniform_real_distribution<float>(min_width, max_width)(rng);
  return s;
}

void swapSector(VoxelRows& into, const Eigen::Vector3f& into_sensor, const VoxelRows& from,
                const Eigen::Isometry3f& from_to_into, const AzimuthSector& sector) {
  if (from.num_features != into.num_features) {
    throw Error(ErrorCode::kMismatch, "swapSector: features",
                std::to_string(from.num_features) + " per voxel in the other scene, " +
                    std::to_string(into.num_features) + " in this one");
  }
  const std::size_t f = into.num_features;
  const auto inSector = [&](const Eigen::Vector3f& p) {
    return sector.contains(std::atan2(p.y() - into_sensor.y(), p.x() - into_sensor.x()));
  };
  VoxelRows out;
  out.num_features = f;
  const auto take = [&](const VoxelRows& rows, std::size_t i, const Eigen::Vector3f& p, std::int64_t instance) {
    out.points.insert(out.points.end(), {p.x(), p.y(), p.z()});
    out.features.insert(out.features.end(), rows.features.begin() + static_cast<std::ptrdiff_t>(f * i),
                        rows.features.begin() + static_cast<std::ptrdiff_t>(f * (i + 1)));
    out.learning.push_back(rows.learning[i]);
    out.instance.push_back(instance);
  };
  std::int64_t largest = 0;
  for (std::size_t i = 0; i < into.size(); ++i) {
    const Eigen::Vector3f p = Eigen::Map<const Eigen::Vector3f>(&into.points[3 * i]);
    largest = std::max(largest, into.instance[i]);
    if (!inSector(p)) take(into, i, p, into.instance[i]);
  }
  for (std::size_t i = 0; i < from.size(); ++i) {
    const Eigen::Vector3f p = from_to_into * Eigen::Map<const Eigen::Vector3f>(&from.points[3 * i]);
    if (inSector(p)) take(from, i, p, from.instance[i] > 0 ? from.instance[i] + largest : 0);
  }
  into = std::move(out);
}

}  // namespace pls4d::model
