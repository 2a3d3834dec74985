#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

namespace pls4d::volume {

// A small deterministic generator (splitmix64): the same seed gives the same stream on every
// platform, unlike std:: distributions.
class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next();
  // Uniform in the open interval (0, 1).
  double uniform();

 private:
  std::uint64_t state_;
};

// Mixes a seed with a stream id (e.g. a frame index) into an independent seed.
std::uint64_t mixSeed(std::uint64_t seed, std::uint64_t stream);

// k distinct indices of `weights` (weights > 0) drawn without replacement with probability
// proportional to the weights (Efraimidis & Spirakis 2006: key u^(1/w), keep the k largest),
// selected with nth_element: O(n), not O(n k). Returned in increasing order. k >= n gives all.
// Zero weights are drawn only once the positive ones are exhausted. Throws pls4d::Error
// (kInvalidArgument) for a negative or non-finite weight.
std::vector<std::uint32_t> weightedSampleWithoutReplacement(const std::vector<float>& weights, std::size_t k,
                                                            SplitMix64& rng);

// k distinct indices of 0..n-1 drawn uniformly (partial Fisher-Yates), increasing order.
std::vector<std::uint32_t> uniformSampleWithoutReplacement(std::size_t n, std::size_t k, SplitMix64& rng);

}  // namespace pls4d::volume
