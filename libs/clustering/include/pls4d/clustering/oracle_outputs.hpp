#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

#include "pls4d/clustering/cluster_input.hpp"

namespace pls4d::clustering {

// Constructed "network" outputs from ground truth, for tests, benchmarks and an upper-bound
// mode of the pipeline: embedding = instance centre (first 3 dims) and a random per-instance
// code (other dims) plus noise; objectness = Gaussian closeness to the instance centre,
// min-max normalised per instance as in the reference training target; constant variances.
struct OracleOptions {
  std::size_t embedding_dim = 8;     // >= 3
  // Std-dev of the per-point noise vector's length over all dims (each dim gets
  // embedding_noise / sqrt(embedding_dim)), so that membership does not depend on the width.
  float embedding_noise = 0.05f;
  float code_scale = 10.0f;          // per-instance code dims uniform in [-scale, scale]
  float embedding_variance = 0.2f;
  float xyz_variance = 16.0f;        // m^2; objects are a few metres long and move
  float time_variance = 100.0f;      // loose: identity over time is carried by the embedding
  float objectness_sigma_m = 1.0f;
  std::uint32_t seed = 1;
};

struct OracleOutputs {
  std::vector<float> embedding;   // N x embedding_dim
  std::vector<float> variance;    // N x (embedding_dim + 4)
  std::vector<float> objectness;  // N
  std::size_t embedding_dim = 0;
};

// gt_instance: per point, 0 = no instance; ids need not be dense. Throws kInvalidArgument for
// embedding_dim < 3 or null inputs.
OracleOutputs makeOracleOutputs(const float* xyz, std::size_t num_points, const std::uint32_t* gt_instance,
                                const OracleOptions& options);

// A ClusterInput over the oracle outputs and the caller's xyz, time and semantic arrays.
ClusterInput oracleInput(const OracleOutputs& outputs, const float* xyz, const float* time,
                         const std::uint8_t* semantic, std::size_t num_points);

}  // namespace pls4d::clustering
