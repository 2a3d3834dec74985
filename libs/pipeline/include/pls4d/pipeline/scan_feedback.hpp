#pragma once
#include "pls4d/model/network_io.hpp"
#include "pls4d/volume/scan_predictions.hpp"
#include "pls4d/volume/volume.hpp"

namespace pls4d::pipeline {

// The network's predictions for every raw point of the volume's current scan: what the sampler
// samples that scan by once it is a past scan (paper Sec. 3.2). They come from the network alone,
// so the services send them from the inference worker, before clustering and tracking: the next
// volume need not wait for those. A point outside the volume (outside the validity range) gets
// class 0 and objectness 0. Throws pls4d::Error (kMismatch) when outputs and volume differ in
// size or a current point's raw index is outside its scan.
volume::ScanPredictions currentScanPredictions(const volume::Volume& volume, const model::NetworkOutput& outputs);

}  // namespace pls4d::pipeline
