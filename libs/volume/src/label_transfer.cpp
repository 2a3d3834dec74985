#include "pls4d/volume/label_transfer.hpp"

#include <nanoflann.hpp>

#include "pls4d/core/error.hpp"

namespace pls4d::volume {
namespace {

// nanoflann dataset adaptor over a strided float array (no copy).
struct StridedCloud {
  const float* xyz;
  std::size_t count;
  std::size_t stride;
  std::size_t kdtree_get_point_count() const { return count; }
  float kdtree_get_pt(std::size_t i, std::size_t dim) const { return xyz[i * stride + dim]; }
  template <class Box>
  bool kdtree_get_bbox(Box&) const {
    return false;
  }
};

using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, StridedCloud>, StridedCloud, 3,
                                                 std::uint32_t>;

}  // namespace

std::vector<std::uint32_t> nearestSourceIndices(const float* source_xyz, std::size_t source_count,
                                                std::size_t source_stride, const float* query_xyz,
                                                std::size_t query_count, std::size_t query_stride) {
  std::vector<std::uint32_t> nearest(query_count, 0);
  if (query_count == 0) return nearest;
  if (source_count == 0 || source_xyz == nullptr) {
    throw Error(ErrorCode::kInvalidArgument, "nearestSourceIndices", "queries but no source points");
  }
  if (query_xyz == nullptr || source_stride < 3 || query_stride < 3) {
    throw Error(ErrorCode::kInvalidArgument, "nearestSourceIndices", "null query array or stride < 3");
  }
  const StridedCloud cloud{source_xyz, source_count, source_stride};
  Tree tree(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  tree.buildIndex();
  for (std::size_t q = 0; q < query_count; ++q) {
    std::uint32_t index = 0;
    float dist2 = 0.0f;
    tree.knnSearch(query_xyz + q * query_stride, 1, &index, &dist2);
    nearest[q] = index;
  }
  return nearest;
}

std::vector<std::uint32_t> transferLabelsNearest(const float* source_xyz, std::size_t source_count,
                                                 std::size_t source_stride,
                                                 const std::vector<std::uint32_t>& source_labels,
                                                 const float* query_xyz, std::size_t query_count,
                                                 std::size_t query_stride) {
  if (source_labels.size() != source_count) {
    throw Error(ErrorCode::kMismatch, "transferLabelsNearest",
                std::to_string(source_labels.size()) + " labels for " + std::to_string(source_count) + " source points");
  }
  std::vector<std::uint32_t> labels =
      nearestSourceIndices(source_xyz, source_count, source_stride, query_xyz, query_count, query_stride);
  for (auto& l : labels) l = source_labels[l];
  return labels;
}

}  // namespace pls4d::volume
