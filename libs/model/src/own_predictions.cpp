#include "pls4d/model/own_predictions.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "pls4d/core/error.hpp"

namespace pls4d::model {
namespace {

void expectSize(std::size_t got, std::size_t want, const char* what) {
  if (got != want)
    throw Error(ErrorCode::kInvalidArgument, std::string("OwnPredictions::remember: ") + what,
                std::to_string(got) + " values, expected " + std::to_string(want));
}

}  // namespace

std::size_t OwnPredictions::addSequence(std::vector<volume::ScanPredictions> truth) {
  sequences_.push_back(std::move(truth));
  return sequences_.size() - 1;
}

void OwnPredictions::remember(std::size_t sequence, std::size_t frame, const volume::Volume& volume,
                              const std::vector<std::uint32_t>& origin,
                              const std::vector<std::uint32_t>& point_to_voxel, std::size_t voxels,
                              const CropPredictions& crop) {
  volume::ScanPredictions& scan = sequences_.at(sequence).at(frame);
  expectSize(point_to_voxel.size(), origin.size(), "point_to_voxel");
  expectSize(volume.source_index.size(), volume.size(), "volume.source_index");
  if (crop.crop == nullptr || (!crop.crop->empty() && (crop.objectness == nullptr || crop.learning_class == nullptr)))
    throw Error(ErrorCode::kInvalidArgument, "OwnPredictions::remember: crop", "no crop or no outputs");
  std::vector<std::int64_t> row(voxels, -1);
  for (std::size_t j = 0; j < crop.crop->size(); ++j) {
    const std::size_t voxel = (*crop.crop)[j];
    if (voxel >= voxels)
      throw Error(ErrorCode::kInvalidArgument, "OwnPredictions::remember: crop",
                  "voxel " + std::to_string(voxel) + " of " + std::to_string(voxels));
    row[voxel] = static_cast<std::int64_t>(j);
  }
  const std::size_t current = volume.currentSize();
  for (std::size_t p = 0; p < origin.size(); ++p) {
    const std::uint32_t i = origin[p];
    if (i >= current) continue;  // a past scan's point, or a pasted one
    if (point_to_voxel[p] >= voxels)
      throw Error(ErrorCode::kInvalidArgument, "OwnPredictions::remember: point_to_voxel",
                  "voxel " + std::to_string(point_to_voxel[p]) + " of " + std::to_string(voxels));
    const std::int64_t j = row[point_to_voxel[p]];
    if (j < 0) continue;  // outside the crop
    const float objectness = crop.objectness[j];
    if (!std::isfinite(objectness)) continue;
    const std::uint32_t raw = volume.source_index[i];
    if (raw >= scan.objectness.size() || raw >= scan.learning_class.size())
      throw Error(ErrorCode::kInvalidArgument, "OwnPredictions::remember: volume.source_index",
                  "raw point " + std::to_string(raw) + " of a frame of " + std::to_string(scan.objectness.size()));
    scan.objectness[raw] = std::clamp(objectness, 0.0f, 1.0f);
    scan.learning_class[raw] = static_cast<std::uint8_t>(std::clamp<std::int64_t>(crop.learning_class[j], 0, 255));
  }
}

}  // namespace pls4d::model
