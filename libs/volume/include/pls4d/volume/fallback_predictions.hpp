#pragma once
#include <cstddef>

#include "pls4d/alignment/aligned_scan.hpp"
#include "pls4d/volume/scan_predictions.hpp"

namespace pls4d::volume {

// Stand-in predictions for a past scan whose own have not arrived (the chain is behind the
// sensor), so that the scan still joins its volume instead of the window being cut.

// Each valid point of `scan` takes the objectness and class of the nearest valid point of
// `source` (both in the common frame; objects move little between neighbouring scans). Points
// without a position get objectness 0 and class 0. Uniform when `source` has no valid point.
// Throws pls4d::Error (kMismatch) when `source_predictions` does not match `source` in size.
ScanPredictions nearestPredictions(const alignment::AlignedScan& scan, const alignment::AlignedScan& source,
                                   const ScanPredictions& source_predictions);

// Every point alike: objectness 0 (sampling weight = the strategy's offset), class 0 (unlabeled).
ScanPredictions uniformPredictions(std::size_t points);

}  // namespace pls4d::volume
