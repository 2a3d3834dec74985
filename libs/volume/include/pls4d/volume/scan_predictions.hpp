#pragma once
#include <cstdint>
#include <vector>

namespace pls4d::volume {

// What the network predicted for every raw point of a scan when it was processed (or ground
// truth in training mode): the input of past-scan sampling.
struct ScanPredictions {
  std::vector<float> objectness;             // per point, in [0, 1]
  std::vector<std::uint8_t> learning_class;  // per point, 0..19; things are 1..8
};

}  // namespace pls4d::volume
