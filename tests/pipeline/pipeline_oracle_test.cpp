// The chain without the network: oracle outputs from ground truth through sampling, clustering
// and association must give near-perfect association and exact semantics.
#include <gtest/gtest.h>

#include "pls4d/core/error.hpp"
#include "pls4d/metrics/evaluator.hpp"
#include "pls4d/pipeline/oracle_backend.hpp"
#include "pls4d/pipeline/pipeline.hpp"
#include "pls4d/synth/generator.hpp"

namespace pls4d::pipeline {
namespace {

synth::GeneratedSequence smallSequence(int frames, std::uint64_t seed, int azimuth_steps = 768) {
  auto o = synth::loadDefaultSynthOptions();
  o.seed = seed;
  o.frames = frames;
  o.sensor.azimuth_steps = azimuth_steps;  // fewer rays keep a test fast
  return synth::generateSequence(o, "00");
}

PipelineOptions oracleOptions() {
  PipelineOptions o = loadDefaultPipelineOptions();
  o.backend = BackendKind::kOracle;
  return o;
}

Pipeline oracleChain() {
  const PipelineOptions options = oracleOptions();
  LabelConfig labels = LabelConfig::load(options.label_config);
  auto backend = CreateOracleBackend(labels);
  return Pipeline(options, std::move(labels), std::move(backend));
}

std::vector<std::vector<std::uint32_t>> runAll(const synth::GeneratedSequence& seq, metrics::Evaluator* eval) {
  Pipeline chain = oracleChain();
  std::vector<std::vector<std::uint32_t>> out;
  for (const auto& frame : seq.frames) {
    LabelledScan s = chain.process(frame);
    EXPECT_EQ(s.labels.size(), frame.cloud.size());
    if (eval) eval->addFrame(seq.id, frame.labels, s.labels);
    out.push_back(std::move(s.labels));
  }
  return out;
}

}  // namespace

TEST(PipelineOracleTest, PerfectOutputsGiveExactSemanticsAndStrongAssociation) {
  // Full HDL-64E resolution: at lower resolution far objects are a handful of points, which the
  // output filter (min_output_points) drops by design.
  const auto seq = smallSequence(12, 7, 2048);
  const LabelConfig labels = LabelConfig::loadDefault();
  metrics::Evaluator eval(labels, metrics::loadDefaultMetricsOptions());
  runAll(seq, &eval);
  const auto summary = eval.summary();
  ASSERT_TRUE(summary.lstq.has_value());
  EXPECT_NEAR(summary.lstq->s_cls, 1.0, 1e-9);
  EXPECT_GT(summary.lstq->s_assoc, 0.8) << "association with oracle outputs";
  EXPECT_GT(summary.lstq->lstq, 0.9);
}

TEST(PipelineOracleTest, RunsAreBitIdentical) {
  const auto seq = smallSequence(6, 3);
  EXPECT_EQ(runAll(seq, nullptr), runAll(seq, nullptr));
}

TEST(PipelineOracleTest, OracleWithoutLabelsIsAClearError) {
  auto seq = smallSequence(1, 3);
  seq.frames[0].labels.clear();
  Pipeline chain = oracleChain();
  EXPECT_THROW(chain.process(seq.frames[0]), Error);
}

}  // namespace pls4d::pipeline
