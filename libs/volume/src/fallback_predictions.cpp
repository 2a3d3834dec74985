#include "pls4d/volume/fallback_predictions.hpp"

#include <cstdint>
#include <string>
#include <vector>

#include "pls4d/core/error.hpp"
#include "pls4d/volume/label_transfer.hpp"

namespace pls4d::volume {
namespace {

// xyz of the valid points (invalid ones are NaN and must not enter a k-d tree) and their indices.
struct ValidPoints {
  std::vector<float> xyz;
  std::vector<std::uint32_t> index;
};

ValidPoints validPoints(const alignment::AlignedScan& scan) {
  ValidPoints v;
  v.xyz.reserve(scan.size() * 3);
  v.index.reserve(scan.size());
  const float* p = scan.world_points.data();
  for (std::size_t i = 0; i < scan.size(); ++i) {
    if (!scan.valid(i)) continue;
    v.xyz.insert(v.xyz.end(), p + i * PointCloud::kStride, p + i * PointCloud::kStride + 3);
    v.index.push_back(static_cast<std::uint32_t>(i));
  }
  return v;
}

}  // namespace

ScanPredictions uniformPredictions(std::size_t points) {
  ScanPredictions p;
  p.objectness.assign(points, 0.0f);
  p.learning_class.assign(points, 0);
  return p;
}

ScanPredictions nearestPredictions(const alignment::AlignedScan& scan, const alignment::AlignedScan& source,
                                   const ScanPredictions& source_predictions) {
  if (source_predictions.objectness.size() != source.size() || source_predictions.learning_class.size() != source.size()) {
    throw Error(ErrorCode::kMismatch, "fallback predictions: frame " + std::to_string(source.id.frame),
                "predictions of " + std::to_string(source_predictions.objectness.size()) + " points for a scan of " +
                    std::to_string(source.size()));
  }
  ScanPredictions out = uniformPredictions(scan.size());
  const ValidPoints from = validPoints(source);
  if (from.index.empty()) return out;
  const ValidPoints to = validPoints(scan);
  const auto nearest = nearestSourceIndices(from.xyz.data(), from.index.size(), 3, to.xyz.data(), to.index.size(), 3);
  for (std::size_t q = 0; q < to.index.size(); ++q) {
    const std::uint32_t s = from.index[nearest[q]];
    out.objectness[to.index[q]] = source_predictions.objectness[s];
    out.learning_class[to.index[q]] = source_predictions.learning_class[s];
  }
  return out;
}

}  // namespace pls4d::volume
