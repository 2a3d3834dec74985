#include "pls4d/volume/volume.hpp"

#include "pls4d/volume/label_transfer.hpp"

namespace pls4d::volume {

GridResult subsampleVolume(const Volume& volume, float voxel_size) {
  const std::size_t n = volume.size();
  std::vector<float> features(n * 2);
  for (std::size_t i = 0; i < n; ++i) {
    features[2 * i] = volume.z_sensor[i];
    features[2 * i + 1] = volume.t[i];
  }
  GridInput in;
  in.xyz = volume.xyz.data();
  in.count = n;
  in.features = features.data();
  in.num_features = 2;
  in.labels = volume.labels.size() == n && n > 0 ? volume.labels.data() : nullptr;
  return gridSubsample(in, voxel_size);
}

std::vector<std::uint32_t> labelsForScan(const Volume& volume, const std::vector<std::uint32_t>& volume_labels,
                                         const alignment::AlignedScan& scan) {
  std::vector<std::uint32_t> labels = transferLabelsNearest(volume.xyz.data(), volume.size(), 3, volume_labels,
                                                            scan.world_points.data(), scan.size(), PointCloud::kStride);
  for (std::size_t i = 0; i < scan.size(); ++i) {
    if (!scan.valid(i)) labels[i] = 0;  // no position, no neighbour: unlabeled
  }
  return labels;
}

}  // namespace pls4d::volume
