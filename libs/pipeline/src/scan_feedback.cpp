#include "pls4d/pipeline/scan_feedback.hpp"

#include <string>

#include "pls4d/core/error.hpp"

namespace pls4d::pipeline {

volume::ScanPredictions currentScanPredictions(const volume::Volume& volume, const model::NetworkOutput& outputs) {
  if (outputs.size() != volume.size() || outputs.semantic.size() != volume.size())
    throw Error(ErrorCode::kMismatch, "scan feedback",
                "network outputs for " + std::to_string(outputs.size()) + " points, volume has " +
                    std::to_string(volume.size()));
  // The current scan's valid points are in the volume, at [0, currentSize()).
  const std::size_t m = volume.currentScanSize();
  volume::ScanPredictions p;
  p.objectness.assign(m, 0.0f);
  p.learning_class.assign(m, 0);
  for (std::size_t i = 0; i < volume.currentSize(); ++i) {
    const std::uint32_t raw = volume.source_index[i];
    if (raw >= m)
      throw Error(ErrorCode::kMismatch, "scan feedback",
                  "current point " + std::to_string(i) + " has source index " + std::to_string(raw) +
                      " >= scan size " + std::to_string(m));
    p.objectness[raw] = outputs.objectness[i];
    p.learning_class[raw] = outputs.semantic[i];
  }
  return p;
}

}  // namespace pls4d::pipeline
