#include "grid_subsample.hpp"

#include <cmath>
#include <unordered_map>

namespace pls4d::model::detail {

GridSample gridSubsample(const std::vector<Eigen::Vector3f>& points, float grid) {
  GridSample out;
  out.assignment.resize(points.size());
  std::unordered_map<uint64_t, int64_t> voxel_of;
  voxel_of.reserve(points.size());
  std::vector<Eigen::Vector3d> sums;
  std::vector<int> counts;
  const double inv = 1.0 / grid;
  for (std::size_t i = 0; i < points.size(); ++i) {
    // 21 bits per axis: +-1e6 voxels, i.e. +-60 km at 6 cm; volumes are far smaller.
    auto cell = [&](int a) {
      return static_cast<uint64_t>(static_cast<int64_t>(std::floor(points[i][a] * inv)) + (1 << 20)) & 0x1FFFFFu;
    };
    const uint64_t key = cell(0) | (cell(1) << 21) | (cell(2) << 42);
    const auto [it, inserted] = voxel_of.try_emplace(key, static_cast<int64_t>(sums.size()));
    if (inserted) {
      sums.emplace_back(Eigen::Vector3d::Zero());
      counts.push_back(0);
    }
    sums[it->second] += points[i].cast<double>();
    ++counts[it->second];
    out.assignment[i] = it->second;
  }
  out.points.resize(sums.size());
  for (std::size_t v = 0; v < sums.size(); ++v) {
    out.points[v] = (sums[v] / counts[v]).cast<float>();
  }
  return out;
}

}  // namespace pls4d::model::detail
