#pragma once
#include <cstdint>
#include <vector>

#include "pls4d/core/ids.hpp"

namespace pls4d::pipeline {

// Milliseconds spent in each stage for one scan, and the sizes that drive them.
struct StageTimings {
  double align_ms = 0.0;
  double volume_ms = 0.0;
  double inference_ms = 0.0;
  double track_ms = 0.0;
  std::size_t scan_points = 0;
  std::size_t volume_points = 0;
  double totalMs() const { return align_ms + volume_ms + inference_ms + track_ms; }
};

// The pipeline's answer for one scan: per raw point of the scan, in file order.
struct LabelledScan {
  FrameId id;
  double stamp = 0.0;
  std::vector<std::uint32_t> labels;  // encodeLabel(raw semantic id, persistent instance id)
  std::vector<float> objectness;      // predicted objectness
  std::size_t invalid_points = 0;     // outside the validity range: no prediction, label 0
  StageTimings timings;
};

}  // namespace pls4d::pipeline
