#pragma once
#include <memory>

#include "pls4d/core/label_config.hpp"
#include "pls4d/model/inference.hpp"
#include "pls4d/pipeline/pipeline_options.hpp"
#include "pls4d/volume/volume.hpp"

namespace pls4d::pipeline {

// The network stage: per-point outputs for every point of a 4D volume.
class InferenceBackend {
 public:
  virtual ~InferenceBackend() = default;
  // Throws pls4d::Error on bad input (empty volume; the oracle needs Volume::labels).
  virtual model::NetworkOutput infer(const volume::Volume& volume) = 0;
};

// The backend `options.backend` names (the network loads `options.checkpoint`).
std::unique_ptr<InferenceBackend> CreateInferenceBackend(const PipelineOptions& options, const LabelConfig& labels);

// The network's input for a volume: x, y, z, t and the current-sensor z of each point.
model::NetworkInput networkInput(const volume::Volume& volume);

}  // namespace pls4d::pipeline
