// The per-head oracles (oracle:semantic, oracle:objectness, oracle:embedding): the shipped
// network's outputs with exactly one head's replaced by the oracle's.
#include <random>

#include <gtest/gtest.h>

#include "pls4d/core/error.hpp"
#include "pls4d/core/ids.hpp"
#include "pls4d/pipeline/network_backend.hpp"
#include "pls4d/pipeline/pipeline_options.hpp"

namespace pls4d::pipeline {
namespace {

// One scan: a car (instance 1) on a road, 2000 points.
volume::Volume carOnRoad() {
  volume::Volume v;
  v.sequence = "00";
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-1.f, 1.f);
  const std::size_t n = 2000;
  for (std::size_t i = 0; i < n; ++i) {
    const bool car = i < 400;
    v.xyz.insert(v.xyz.end(), {car ? 5.f + u(rng) : 10.f * u(rng), car ? 1.f * u(rng) : 10.f * u(rng),
                               car ? -1.f + 0.7f * (u(rng) + 1.f) : -1.73f});
    v.t.push_back(0.f);
    v.z_sensor.push_back(v.xyz.back());
    v.remission.push_back(volume::remissionCode(car ? 0.35f : 0.2f));  // paint, asphalt
    v.source_frame.push_back(0);
    v.source_index.push_back(static_cast<std::uint32_t>(i));
    v.labels.push_back(car ? encodeLabel(10, 1) : encodeLabel(40, 0));  // car | road
  }
  v.frames = {0};
  v.scan_begin = {0, n};
  return v;
}

model::NetworkOutput infer(PipelineOptions options, BackendKind kind, const volume::Volume& v) {
  options.backend = kind;
  return CreateInferenceBackend(options, LabelConfig::load(options.label_config))->infer(v);
}

TEST(OracleHeadBackendTest, EachReplacesExactlyItsHeadWithTheOracles) {
  const PipelineOptions options = loadDefaultPipelineOptions();
  const auto v = carOnRoad();
  const auto net = infer(options, BackendKind::kNetwork, v);
  const auto truth = infer(options, BackendKind::kOracle, v);
  ASSERT_NE(net.semantic, truth.semantic) << "a test that cannot tell the heads apart";
  ASSERT_NE(net.objectness, truth.objectness);

  const auto sem = infer(options, BackendKind::kOracleSemantic, v);
  EXPECT_EQ(sem.semantic, truth.semantic);
  EXPECT_EQ(sem.semantic_probability, truth.semantic_probability);
  EXPECT_EQ(sem.objectness, net.objectness);
  // The true classes may call things what the network calls stuff, so the embedding heads ran on
  // every voxel there: the network's thing points get the same rows, the others rows of their own.
  ASSERT_EQ(sem.row.size(), v.size());
  std::size_t net_things = 0;
  const auto dim = static_cast<std::size_t>(net.embedding_dim);
  for (std::size_t i = 0; i < v.size(); ++i) {
    ASSERT_NE(sem.row[i], model::NetworkOutput::kNoRow) << i;
    if (net.row[i] == model::NetworkOutput::kNoRow) continue;
    ++net_things;
    for (std::size_t d = 0; d < dim; ++d) {
      EXPECT_NEAR(sem.embedding[dim * sem.row[i] + d], net.embedding[dim * net.row[i] + d], 1e-5f) << i;
    }
  }
  EXPECT_LT(net_things, v.size());

  const auto obj = infer(options, BackendKind::kOracleObjectness, v);
  EXPECT_EQ(obj.objectness, truth.objectness);
  EXPECT_EQ(obj.semantic, net.semantic);
  EXPECT_EQ(obj.embedding, net.embedding);

  const auto emb = infer(options, BackendKind::kOracleEmbedding, v);
  EXPECT_EQ(emb.embedding_dim, truth.embedding_dim);
  EXPECT_EQ(emb.embedding, truth.embedding);
  EXPECT_EQ(emb.variance, truth.variance);
  EXPECT_EQ(emb.semantic, net.semantic);
  EXPECT_EQ(emb.objectness, net.objectness);
}

TEST(OracleHeadBackendTest, NamesParseAndOnlyTheNetworkNeedsNoGroundTruth) {
  for (const char* name : {"oracle:semantic", "oracle:objectness", "oracle:embedding", "oracle"}) {
    const BackendKind kind = parseBackend(name, "test");
    EXPECT_STREQ(toString(kind), name);
    EXPECT_TRUE(needsGroundTruth(kind)) << name;
  }
  EXPECT_FALSE(needsGroundTruth(parseBackend("network", "test")));
  EXPECT_THROW(parseBackend("oracle:variance", "test"), Error);
}

}  // namespace
}  // namespace pls4d::pipeline
