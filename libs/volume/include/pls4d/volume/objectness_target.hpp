#pragma once
#include <cstdint>
#include <vector>

#include "pls4d/core/label_config.hpp"
#include "pls4d/core/point_cloud.hpp"
#include "pls4d/volume/scan_predictions.hpp"

namespace pls4d::volume {

// Ground-truth objectness (reference code's target, used for the loss and for training-mode
// sampling): for each thing instance (raw semantic id, instance id) with a thing learning class
// and instance id > 0, g = exp(-d^2 / (2 sigma^2)) with d the distance to the centre of the
// instance's axis-aligned box, min-max normalised per instance to [0, 1] (a one-point instance
// or one whose points are all equally far gets 1). All other points get 0.
// Throws pls4d::Error (kMismatch) when labels and points differ in count, kInvalidArgument for
// sigma <= 0.
std::vector<float> groundTruthObjectness(const PointCloud& points, const std::vector<std::uint32_t>& labels,
                                         const LabelConfig& config, float sigma);

// Ground truth in the shape of predictions: objectness as above and the learning class of each
// raw label (unknown raw ids become 0). Feeds VolumeBuilder in training mode.
ScanPredictions groundTruthPredictions(const PointCloud& points, const std::vector<std::uint32_t>& labels,
                                       const LabelConfig& config, float sigma);

}  // namespace pls4d::volume
