#pragma once
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "pls4d/synth/primitive.hpp"

namespace pls4d::synth {

// Acceleration structure for casting LiDAR rays: a uniform 2-D grid over the xy footprints of
// the primitives near the sensor, walked cell by cell along the ray (Amanatides & Woo). The
// ground is analytic (z = 0) and handled by the caller. Written here because no packaged
// library casts rays against analytic boxes, cylinders and ellipsoids (PCL and nanoflann only
// query points; Embree is not packaged with an API that fits and would need triangle meshes).
class RayGrid {
 public:
  // Bins the primitives whose footprint overlaps the square of half size `half_extent` around
  // `center`. Keeps a pointer to `primitives`: they must outlive the grid's use.
  void build(const std::vector<Primitive>& primitives, const Eigen::Vector2f& center, float half_extent, float cell);

  // First primitive hit by o + t d (d unit, o inside the grid) with t < t_max: its index in the
  // vector given to build(), or -1. t_hit receives the distance.
  int cast(const Eigen::Vector3f& o, const Eigen::Vector3f& d, float t_max, float& t_hit) const;


 private:
  const std::vector<Primitive>* primitives_ = nullptr;
  Eigen::Vector2f origin_ = Eigen::Vector2f::Zero();
  float cell_ = 1.0f, inv_cell_ = 1.0f;
  int n_ = 0;
  std::vector<std::uint32_t> cell_start_;  // CSR: items of cell k are items_[start[k]..start[k+1])
  std::vector<std::uint32_t> items_;
  std::vector<float> cell_top_;            // highest primitive top per cell, to skip rays above
};

// Reference for tests and the benchmark: tests every primitive.
int castBruteForce(const std::vector<Primitive>& primitives, const Eigen::Vector3f& o, const Eigen::Vector3f& d,
                   float t_max, float& t_hit);

}  // namespace pls4d::synth
