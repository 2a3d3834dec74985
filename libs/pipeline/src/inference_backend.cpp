#include "pls4d/pipeline/inference_backend.hpp"

#include "pls4d/clustering/oracle_outputs.hpp"
#include "pls4d/core/error.hpp"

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

// Ground truth in the network's place: measures what clustering, association and sampling
// reach with perfect outputs, and lets the chain run where no model is trained yet.
class OracleBackend : public InferenceBackend {
 public:
  explicit OracleBackend(const LabelConfig& labels) : labels_(labels) {}

  model::NetworkOutput infer(const volume::Volume& volume) override {
    if (volume.labels.size() != volume.size()) {
      throw Error(ErrorCode::kInvalidArgument, "oracle backend",
                  "needs ground-truth labels for every volume point (frame " +
                      std::to_string(volume.frames.empty() ? 0 : volume.frames[0]) + " has none)");
    }
    const std::size_t n = volume.size();
    model::NetworkOutput out;
    out.semantic.resize(n);
    std::vector<std::uint32_t> instance(n, 0);
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint32_t label = volume.labels[i];
      const std::uint8_t c = labels_.toLearning(semanticOf(label));
      out.semantic[i] = c == LabelConfig::kUnknown ? 0 : c;
      // An object is the pair (semantic, instance) in SemanticKITTI.
      if (labels_.isThing(out.semantic[i]) && instanceOf(label) > 0) instance[i] = label;
    }
    const auto oracle = clustering::makeOracleOutputs(volume.xyz.data(), n, instance.data(), options_);
    out.embedding_dim = static_cast<int>(oracle.embedding_dim);
    out.embedding = oracle.embedding;
    out.variance = oracle.variance;
    out.objectness = oracle.objectness;
    out.semantic_probability.assign(n, 1.0f);
    return out;
  }

 private:
  LabelConfig labels_;  // a copy: the caller's may move
  clustering::OracleOptions options_;
};

}  // namespace

model::NetworkInput networkInput(const volume::Volume& volume) {
  model::NetworkInput in;
  const std::size_t n = volume.size();
  in.xyzt.resize(n * 4);
  for (std::size_t i = 0; i < n; ++i) {
    in.xyzt[i * 4 + 0] = volume.xyz[i * 3 + 0];
    in.xyzt[i * 4 + 1] = volume.xyz[i * 3 + 1];
    in.xyzt[i * 4 + 2] = volume.xyz[i * 3 + 2];
    in.xyzt[i * 4 + 3] = volume.t[i];
  }
  in.sensor_z = volume.z_sensor;
  return in;
}

std::unique_ptr<InferenceBackend> CreateInferenceBackend(const PipelineOptions& options, const LabelConfig& labels) {
  if (options.backend == BackendKind::kOracle) return std::make_unique<OracleBackend>(labels);
  return std::make_unique<NetworkBackend>(options);
}

}  // namespace pls4d::pipeline
