#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace pls4d::model::detail {

// Interim hash-grid subsampler until pls4d::volume ships its own (then this file goes away).
// Output: one point per occupied voxel (barycentre), in order of first occurrence, and for each
// input point its output index.
struct GridSample {
  std::vector<Eigen::Vector3f> points;
  std::vector<int64_t> assignment;
};
GridSample gridSubsample(const std::vector<Eigen::Vector3f>& points, float grid);

}  // namespace pls4d::model::detail
