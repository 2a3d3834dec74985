#include "pls4d/pipeline/network_backend.hpp"

#include "pls4d/model/inference.hpp"
#include "pls4d/pipeline/oracle_backend.hpp"

namespace pls4d::pipeline {
namespace {

class NetworkBackend : public InferenceBackend {
 public:
  explicit NetworkBackend(const PipelineOptions& options)
      : network_(model::PanopticNetwork::load(options.checkpoint, inferenceOptions(options))) {}

  model::NetworkOutput infer(const volume::Volume& volume) override { return network_.infer(networkInput(volume)); }

 private:
  static model::InferenceOptions inferenceOptions(const PipelineOptions& options) {
    model::InferenceOptions o;
    o.threads = options.threads;
    o.device = options.device;
    o.subsample_input = true;
    return o;
  }
  model::PanopticNetwork network_;
};

}  // namespace

std::unique_ptr<InferenceBackend> CreateNetworkBackend(const PipelineOptions& options) {
  return std::make_unique<NetworkBackend>(options);
}

std::unique_ptr<InferenceBackend> CreateInferenceBackend(const PipelineOptions& options, const LabelConfig& labels) {
  if (options.backend == BackendKind::kOracle) return CreateOracleBackend(labels);
  return CreateNetworkBackend(options);
}

}  // namespace pls4d::pipeline
