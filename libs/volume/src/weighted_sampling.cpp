#include "pls4d/volume/weighted_sampling.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <utility>

#include "pls4d/core/error.hpp"

namespace pls4d::volume {

std::uint64_t SplitMix64::next() {
  std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

double SplitMix64::uniform() {
  // 53 random bits, shifted by half a step: never 0, never 1 (log(u) stays finite).
  return (static_cast<double>(next() >> 11) + 0.5) * (1.0 / 9007199254740992.0);
}

std::uint64_t mixSeed(std::uint64_t seed, std::uint64_t stream) {
  SplitMix64 g(seed ^ (stream * 0xD1B54A32D192ED03ull + 0x8CB92BA72F3D8DD7ull));
  return g.next();
}

std::vector<std::uint32_t> weightedSampleWithoutReplacement(const std::vector<float>& weights, std::size_t k,
                                                            SplitMix64& rng) {
  const std::size_t n = weights.size();
  for (std::size_t i = 0; i < n; ++i) {
    if (!(weights[i] >= 0.0f) || !std::isfinite(weights[i])) {
      throw Error(ErrorCode::kInvalidArgument, "weightedSampleWithoutReplacement",
                  "weight " + std::to_string(i) + " is negative or not finite");
    }
  }
  std::vector<std::uint32_t> idx;
  if (k >= n) {
    idx.resize(n);
    std::iota(idx.begin(), idx.end(), 0u);
    return idx;
  }
  if (k == 0) return idx;
  // Efraimidis-Spirakis: key = log(u) / w, the k largest keys are a weighted sample without
  // replacement. One u is drawn for every point in index order, so the result depends on the
  // seed only, not on k: a smaller sample is a subset of a larger one. Keys sit beside their
  // index (contiguous pairs) for a cache-friendly nth_element.
  std::vector<std::pair<double, std::uint32_t>> keyed;
  keyed.reserve(n);
  std::vector<std::uint32_t> zero;  // weight 0: key -inf, taken last in index order
  for (std::size_t i = 0; i < n; ++i) {
    const double u = rng.uniform();
    if (weights[i] > 0.0f) {
      keyed.emplace_back(std::log(u) / static_cast<double>(weights[i]), static_cast<std::uint32_t>(i));
    } else {
      zero.push_back(static_cast<std::uint32_t>(i));
    }
  }
  const auto larger = [](const auto& a, const auto& b) {
    return a.first > b.first || (a.first == b.first && a.second < b.second);
  };
  const std::size_t from_keyed = std::min(k, keyed.size());
  std::nth_element(keyed.begin(), keyed.begin() + static_cast<std::ptrdiff_t>(from_keyed), keyed.end(), larger);
  idx.reserve(k);
  for (std::size_t j = 0; j < from_keyed; ++j) idx.push_back(keyed[j].second);
  for (std::size_t j = 0; idx.size() < k; ++j) idx.push_back(zero[j]);
  std::sort(idx.begin(), idx.end());
  return idx;
}

std::vector<std::uint32_t> uniformSampleWithoutReplacement(std::size_t n, std::size_t k, SplitMix64& rng) {
  std::vector<std::uint32_t> idx(n);
  std::iota(idx.begin(), idx.end(), 0u);
  if (k >= n) return idx;
  for (std::size_t i = 0; i < k; ++i) {
    const std::size_t j = i + static_cast<std::size_t>(rng.next() % (n - i));
    std::swap(idx[i], idx[j]);
  }
  idx.resize(k);
  std::sort(idx.begin(), idx.end());
  return idx;
}

}  // namespace pls4d::volume
