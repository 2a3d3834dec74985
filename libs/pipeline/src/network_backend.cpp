#include "pls4d/pipeline/network_backend.hpp"

#include "pls4d/model/inference.hpp"
#include "pls4d/pipeline/class_prior.hpp"
#include "pls4d/pipeline/oracle_backend.hpp"

namespace pls4d::pipeline {
namespace {

class NetworkBackend : public InferenceBackend {
 public:
  // embedding_heads_everywhere: the embedding and variance of every point, not only of those the
  // network classes as things (for an oracle that replaces the classes).
  NetworkBackend(const PipelineOptions& options, const LabelConfig& labels, bool embedding_heads_everywhere = false)
      : network_(model::PanopticNetwork::load(options.checkpoint,
                                              inferenceOptions(options, labels, embedding_heads_everywhere))) {}

  model::NetworkOutput infer(const volume::Volume& volume) override { return network_.infer(networkInput(volume)); }
  void warmUp() override { network_.warmUp(); }

 private:
  static model::InferenceOptions inferenceOptions(const PipelineOptions& options, const LabelConfig& labels,
                                                  bool embedding_heads_everywhere) {
    model::InferenceOptions o;
    o.embedding_heads_on_things = !embedding_heads_everywhere;
    o.class_logit_bias = classPriorBias(labels, options.class_prior);
    o.bias_keeps_kind = options.class_prior_keeps_kind;
    o.test_time_flips = options.test_time_flips;
    o.upsample_to_parent = options.upsample_to_parent;
    o.threads = options.threads;
    o.device = options.device;
    o.subsample_input = true;
    return o;
  }
  model::PanopticNetwork network_;
};

// The network, then one head's outputs replaced by the oracle's (BackendKind::kOracle*).
class OracleHeadBackend : public InferenceBackend {
 public:
  OracleHeadBackend(const PipelineOptions& options, const LabelConfig& labels)
      : head_(options.backend),
        network_(options, labels, head_ == BackendKind::kOracleSemantic),
        oracle_(CreateOracleBackend(labels)) {}
  void warmUp() override { network_.warmUp(); }

  model::NetworkOutput infer(const volume::Volume& volume) override {
    model::NetworkOutput out = network_.infer(volume);
    model::NetworkOutput truth = oracle_->infer(volume);
    switch (head_) {
      case BackendKind::kOracleSemantic:
        out.semantic = std::move(truth.semantic);
        out.semantic_probability = std::move(truth.semantic_probability);
        break;
      case BackendKind::kOracleObjectness:
        out.objectness = std::move(truth.objectness);
        break;
      case BackendKind::kOracleEmbedding:
        out.embedding_dim = truth.embedding_dim;
        out.embedding = std::move(truth.embedding);
        out.variance = std::move(truth.variance);
        out.row = std::move(truth.row);  // the oracle's rows are its points'
        break;
      default:
        break;
    }
    return out;
  }

 private:
  BackendKind head_;
  NetworkBackend network_;
  std::unique_ptr<InferenceBackend> oracle_;
};

}  // namespace

std::unique_ptr<InferenceBackend> CreateNetworkBackend(const PipelineOptions& options, const LabelConfig& labels) {
  return std::make_unique<NetworkBackend>(options, labels);
}

std::unique_ptr<InferenceBackend> CreateInferenceBackend(const PipelineOptions& options, const LabelConfig& labels) {
  if (options.backend == BackendKind::kOracle) return CreateOracleBackend(labels);
  if (options.backend == BackendKind::kNetwork) return CreateNetworkBackend(options, labels);
  return std::make_unique<OracleHeadBackend>(options, labels);
}

}  // namespace pls4d::pipeline
