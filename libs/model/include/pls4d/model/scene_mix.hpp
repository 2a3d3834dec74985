#pragma once
// Scene mixing of training volumes (PolarMix's scene-level swap, torch-free): an azimuth sector
// of one volume's voxels, seen from its current sensor, replaced by another scene's voxels in the
// same sector. 60 real frames give few scenes; mixed halves of two sequences make new ones whose
// every part is still a real scan as the sensor saw it (ranges, densities, occlusion).
#include <cstddef>
#include <cstdint>
#include <random>
#include <vector>

#include <Eigen/Geometry>

namespace pls4d::model {

// Voxel rows of a training volume as the trainer keeps them.
struct VoxelRows {
  std::vector<float> points;           // M x 3, the volume's frame
  std::vector<float> features;         // M x num_features
  std::vector<std::int64_t> learning;  // M, learning class (0 = unlabelled)
  std::vector<std::int64_t> instance;  // M, 1.. per thing instance, 0 = none
  std::size_t num_features = 0;
  std::size_t size() const { return learning.size(); }
};

// Azimuths [begin, begin + width) (radians; width in (0, 2 pi], wrapping past pi) about the
// sensor, in the frame of the volume that keeps the rest.
struct AzimuthSector {
  float begin = 0.0f;
  float width = 0.0f;
  bool contains(float azimuth) const;
};

// A sector of width uniform in [min_width, max_width] at a uniform angle.
AzimuthSector randomSector(float min_width, float max_width, std::mt19937_64& rng);

// `into` keeps its voxels outside `sector` (azimuth about `into_sensor`, a vertical axis) and
// takes those of `from` inside it, `from` moved into `into`'s frame by `from_to_into` (e.g. its
// sensor onto into's, headings aligned). from's instances are renumbered after into's largest,
// so no two objects share an id. Throws pls4d::Error (kMismatch) when the feature widths differ.
void swapSector(VoxelRows& into, const Eigen::Vector3f& into_sensor, const VoxelRows& from,
                const Eigen::Isometry3f& from_to_into, const AzimuthSector& sector);

}  // namespace pls4d::model
