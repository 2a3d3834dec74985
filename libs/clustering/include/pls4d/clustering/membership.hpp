#pragma once
#include <cstddef>
#include <vector>

#include "pls4d/clustering/cluster_input.hpp"
#include "pls4d/clustering/clustering_options.hpp"

namespace pls4d::clustering {

// A seed's Gaussian over the active dims of [embedding, x, y, z, t] (paper Eq. 1), with the
// inverse variances precomputed once per seed so that each candidate costs one pass.
class SeedGaussian {
 public:
  // Throws pls4d::Error(kInvalidArgument) when a variance of the seed is negative or not finite.
  SeedGaussian(const ClusterInput& input, const ClusteringOptions& options, std::size_t seed);
  // The same over a repacked copy of the points (the clusterer's candidates in spatial order):
  // the seed's variances are read from `seed_variance` (embedding_dim + 4 values) instead of
  // input.variance, and errors name the seed as `reported_seed` (its index in the volume).
  SeedGaussian(const ClusterInput& input, const ClusteringOptions& options, std::size_t seed, const float* seed_variance,
               std::size_t reported_seed);

  // Membership probability of `point` under this seed.
  float probability(std::size_t point) const;
  // probability(point) >= the options' threshold, with an early exit for the Gaussian variant.
  bool isMember(std::size_t point) const;

 private:
  float squaredMahalanobis(std::size_t point, float stop_above) const;
  float referenceSum(std::size_t point) const;

  const ClusterInput& input_;
  Membership kind_;
  bool use_embedding_, use_xyz_, use_time_;
  std::size_t seed_;
  float threshold_;
  float cutoff_;  // -2 ln(threshold): Gaussian p >= threshold <=> Mahalanobis^2 <= cutoff
  std::vector<float> inv_var_;  // 1 / (s2 + eps) per dim, layout of ClusterInput::variance
  float variance_sum_ = 0.0f;   // sum over active dims of (s2 + eps), for kReferenceSum
};

// Membership probability of `point` under `seed` (one-off; the clusterer reuses SeedGaussian).
float membership(const ClusterInput& input, const ClusteringOptions& options, std::size_t seed,
                 std::size_t point);

}  // namespace pls4d::clustering
