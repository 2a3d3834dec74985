#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

namespace pls4d::volume {

// For each query point, the index of the nearest source point (nanoflann k-d tree, 3-D L2).
// Both arrays hold points at xyz[i * stride + 0..2]. Throws pls4d::Error (kInvalidArgument)
// when there are queries but no source points.
std::vector<std::uint32_t> nearestSourceIndices(const float* source_xyz, std::size_t source_count,
                                                std::size_t source_stride, const float* query_xyz,
                                                std::size_t query_count, std::size_t query_stride);

// Nearest-neighbour label transfer: each query point takes the label of the nearest labelled
// source point. Used for the temporal-stride strategy's skipped scans and to take voxel
// predictions back to raw points. Throws kMismatch when labels and source points differ in count.
std::vector<std::uint32_t> transferLabelsNearest(const float* source_xyz, std::size_t source_count,
                                                 std::size_t source_stride,
                                                 const std::vector<std::uint32_t>& source_labels,
                                                 const float* query_xyz, std::size_t query_count,
                                                 std::size_t query_stride);

}  // namespace pls4d::volume
