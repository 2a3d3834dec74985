#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace pls4d::model {

// Rigid KPConv kernel: point 0 at the centre, count-1 points on a sphere of `radius` (reference:
// about 0.66 x conv radius). Deterministic for a given seed (a Fibonacci sphere, rotated by a
// seeded random rotation). Throws pls4d::Error for count < 1 or radius <= 0.
std::vector<Eigen::Vector3f> rigidKernelPoints(int count, float radius, uint64_t seed = 42);

}  // namespace pls4d::model
