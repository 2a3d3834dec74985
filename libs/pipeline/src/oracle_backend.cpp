#include "pls4d/pipeline/oracle_backend.hpp"

#include <string>
#include <vector>

#include "pls4d/clustering/oracle_outputs.hpp"
#include "pls4d/core/error.hpp"
#include "pls4d/core/ids.hpp"

namespace pls4d::pipeline {
namespace {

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

std::unique_ptr<InferenceBackend> CreateOracleBackend(const LabelConfig& labels) {
  return std::make_unique<OracleBackend>(labels);
}

}  // namespace pls4d::pipeline
