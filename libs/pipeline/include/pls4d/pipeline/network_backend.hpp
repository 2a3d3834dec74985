#pragma once
// pls4d::network_backend: links LibTorch. Only the binaries that run the network use it.
#include <memory>

#include "pls4d/core/label_config.hpp"
#include "pls4d/pipeline/inference_backend.hpp"
#include "pls4d/pipeline/pipeline_options.hpp"

namespace pls4d::pipeline {

// The trained network of `options.checkpoint`, with the class prior of `labels` at
// `options.class_prior`. Throws pls4d::Error (checkpoint errors, a prior without shares).
std::unique_ptr<InferenceBackend> CreateNetworkBackend(const PipelineOptions& options, const LabelConfig& labels);
// The backend `options.backend` names: the network or the oracle.
std::unique_ptr<InferenceBackend> CreateInferenceBackend(const PipelineOptions& options, const LabelConfig& labels);

}  // namespace pls4d::pipeline
