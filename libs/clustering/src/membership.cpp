#include "pls4d/clustering/membership.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include <Eigen/Core>

#include "pls4d/core/error.hpp"

namespace pls4d::clustering {

SeedGaussian::SeedGaussian(const ClusterInput& input, const ClusteringOptions& options, std::size_t seed)
    : SeedGaussian(input, options, seed, input.variance + seed * input.varianceStride(), seed) {}

SeedGaussian::SeedGaussian(const ClusterInput& input, const ClusteringOptions& options, std::size_t seed, const float* seed_variance,
                           std::size_t reported_seed)
    : input_(input),
      kind_(options.membership),
      use_embedding_(options.use_embedding),
      use_xyz_(options.use_xyz),
      use_time_(options.use_time),
      seed_(seed),
      threshold_(options.membership_threshold),
      cutoff_(-2.0f * std::log(options.membership_threshold)) {
  const std::size_t stride = input.varianceStride();
  const std::size_t d = input.embedding_dim;
  inv_var_.assign(stride, 0.0f);
  const float* s2 = seed_variance;
  auto take = [&](std::size_t k) {
    if (!(s2[k] >= 0.0f) || !std::isfinite(s2[k])) {
      throw Error(ErrorCode::kInvalidArgument, "ClusterInput.variance[" + std::to_string(reported_seed) + "][" + std::to_string(k) + "]",
                  "seed variance must be finite and >= 0, got " + std::to_string(s2[k]));
    }
    const float v = s2[k] + options.variance_epsilon;
    if (!(v > 0.0f)) {
      throw Error(ErrorCode::kInvalidArgument, "ClusterInput.variance[" + std::to_string(reported_seed) + "][" + std::to_string(k) + "]",
                  "zero variance with variance_epsilon 0");
    }
    inv_var_[k] = 1.0f / v;
    variance_sum_ += v;
  };
  if (use_embedding_)
    for (std::size_t k = 0; k < d; ++k) take(k);
  if (use_xyz_)
    for (std::size_t k = d; k < d + 3; ++k) take(k);
  if (use_time_) take(d + 3);
}

float SeedGaussian::squaredMahalanobis(std::size_t j, float stop_above) const {
  const std::size_t d = input_.embedding_dim;
  const std::size_t s = seed_;
  float sum = 0.0f;
  // Spatial and temporal dims first: they are few and usually decide, so the early exit
  // skips most of the embedding for non-members.
  if (use_xyz_) {
    const float* a = input_.xyz + 3 * j;
    const float* b = input_.xyz + 3 * s;
    for (std::size_t k = 0; k < 3; ++k) {
      const float diff = a[k] - b[k];
      sum += diff * diff * inv_var_[d + k];
    }
  }
  if (use_time_) {
    const float diff = input_.time[j] - input_.time[s];
    sum += diff * diff * inv_var_[d + 3];
  }
  if (use_embedding_ && sum <= stop_above) {
    const float* a = input_.embedding + d * j;
    const float* b = input_.embedding + d * s;
    const float* w = inv_var_.data();
    // Eigen's packet reductions vectorise (a plain float loop may not be reordered without
    // -ffast-math); blocks of 64 keep the early exit cheap.
    using Vec = Eigen::Map<const Eigen::ArrayXf>;
    constexpr std::size_t kBlock = 64;
    for (std::size_t k = 0; k < d; k += kBlock) {
      const auto len = static_cast<Eigen::Index>(std::min(kBlock, d - k));
      sum += ((Vec(a + k, len) - Vec(b + k, len)).square() * Vec(w + k, len)).sum();
      if (sum > stop_above) return sum;
    }
  }
  return sum;
}

float SeedGaussian::referenceSum(std::size_t j) const {
  const std::size_t d = input_.embedding_dim;
  const std::size_t s = seed_;
  float sum = 0.0f;
  auto term = [&](float diff, float inv) { return std::exp(-0.5f * diff * diff * inv); };
  if (use_embedding_ && d > 0) {
    using Vec = Eigen::Map<const Eigen::ArrayXf>;
    const auto len = static_cast<Eigen::Index>(d);
    const Vec a(input_.embedding + d * j, len), b(input_.embedding + d * s, len), w(inv_var_.data(), len);
    sum += (-0.5f * (a - b).square() * w).exp().sum();  // Eigen's vectorised exp
  }
  if (use_xyz_) {
    for (std::size_t k = 0; k < 3; ++k) sum += term(input_.xyz[3 * j + k] - input_.xyz[3 * s + k], inv_var_[d + k]);
  }
  if (use_time_) sum += term(input_.time[j] - input_.time[s], inv_var_[d + 3]);
  return sum / variance_sum_;
}

float SeedGaussian::probability(std::size_t point) const {
  if (kind_ == Membership::kReferenceSum) return referenceSum(point);
  return std::exp(-0.5f * squaredMahalanobis(point, std::numeric_limits<float>::infinity()));
}

bool SeedGaussian::isMember(std::size_t point) const {
  if (kind_ == Membership::kReferenceSum) return referenceSum(point) >= threshold_;
  return squaredMahalanobis(point, cutoff_) <= cutoff_;
}

float membership(const ClusterInput& input, const ClusteringOptions& options, std::size_t seed, std::size_t point) {
  validate(input, options);
  if (input.row != nullptr)
    throw Error(ErrorCode::kInvalidArgument, "ClusterInput.row", "membership() reads row i of point i; only Clusterer::cluster takes rows of the things alone");
  if (seed >= input.num_points || point >= input.num_points) {
    throw Error(ErrorCode::kInvalidArgument, "membership", "point index outside the volume");
  }
  return SeedGaussian(input, options, seed).probability(point);
}

}  // namespace pls4d::clustering
