#pragma once
#include <memory>

#include "pls4d/core/label_config.hpp"
#include "pls4d/pipeline/inference_backend.hpp"

namespace pls4d::pipeline {

// Ground truth in the network's place (Volume::labels): measures what clustering, association
// and sampling reach with perfect outputs, and lets the chain run where no model is trained yet.
std::unique_ptr<InferenceBackend> CreateOracleBackend(const LabelConfig& labels);

}  // namespace pls4d::pipeline
