#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

namespace pls4d::volume {

// Input of gridSubsample: views on caller-owned arrays (nothing is copied).
struct GridInput {
  const float* xyz = nullptr;  // point i at xyz[i * xyz_stride + 0..2]
  std::size_t count = 0;
  std::size_t xyz_stride = 3;  // 4 for a PointCloud's interleaved x, y, z, r
  const float* features = nullptr;  // optional: count x num_features, row-major
  std::size_t num_features = 0;
  const std::uint32_t* labels = nullptr;  // optional: one label per point (majority vote)
};

// Result: M voxels, M <= count. Voxels are numbered in order of their first point, so the
// output is deterministic.
struct GridResult {
  std::vector<float> points;           // M x 3: barycentre of the voxel's points
  std::vector<float> features;         // M x num_features: mean of the voxel's features
  std::vector<std::uint32_t> labels;   // M: most frequent label (ties: smallest); empty without labels
  std::vector<std::uint32_t> point_to_voxel;  // count: voxel of each input point
  // Inverse map in CSR form: the points of voxel v are members[offsets[v] .. offsets[v+1]),
  // in increasing index order.
  std::vector<std::uint32_t> offsets;  // M + 1
  std::vector<std::uint32_t> members;  // count
  std::size_t num_features = 0;

  std::size_t size() const { return offsets.empty() ? 0 : offsets.size() - 1; }
};

// Joint grid subsampling (KPConv's grid_subsampling): one point per occupied voxel of edge
// `voxel_size`, at the barycentre of its points, with averaged features and the majority label.
// Hash-based with 64-bit keys from integer voxel coordinates taken relative to the bounding box
// minimum (21 bits per axis: 2^21 voxels, 125 km at 0.06 m, so no overflow where pcl::VoxelGrid
// gives up). Throws pls4d::Error (kInvalidArgument) for a non-positive voxel size, a null array
// with a non-zero count, non-finite coordinates, an extent beyond 2^21 voxels, or threads < 1.
// `threads` share the work; the result does not depend on them.
GridResult gridSubsample(const GridInput& input, float voxel_size, int threads = 1);

}  // namespace pls4d::volume
