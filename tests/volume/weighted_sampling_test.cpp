#include "pls4d/volume/weighted_sampling.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include <gtest/gtest.h>

#include "pls4d/core/error.hpp"

namespace pls4d::volume {
namespace {

TEST(WeightedSamplingTest, ReturnsKDistinctIndicesInIncreasingOrder) {
  SplitMix64 rng(1);
  std::vector<float> w(1000);
  for (std::size_t i = 0; i < w.size(); ++i) w[i] = 0.1f + static_cast<float>(i % 7);
  const auto s = weightedSampleWithoutReplacement(w, 100, rng);
  ASSERT_EQ(s.size(), 100u);
  EXPECT_TRUE(std::is_sorted(s.begin(), s.end()));
  EXPECT_EQ(std::set<std::uint32_t>(s.begin(), s.end()).size(), 100u);
  EXPECT_EQ(weightedSampleWithoutReplacement(w, 5000, rng).size(), 1000u);
  EXPECT_TRUE(weightedSampleWithoutReplacement(w, 0, rng).empty());
}

TEST(WeightedSamplingTest, SingleDrawFrequenciesFollowTheWeights) {
  const std::vector<float> w = {1.0f, 2.0f, 3.0f, 4.0f};
  std::vector<int> hits(4, 0);
  SplitMix64 rng(2);
  const int trials = 40000;
  for (int t = 0; t < trials; ++t) ++hits[weightedSampleWithoutReplacement(w, 1, rng)[0]];
  for (std::size_t i = 0; i < 4; ++i) {
    const double expected = trials * w[i] / 10.0;
    EXPECT_NEAR(hits[i], expected, 4.0 * std::sqrt(expected)) << "index " << i;
  }
}

TEST(WeightedSamplingTest, HeavierPointsAreChosenMoreOften) {
  // Half the points weigh 1.0 (objectness 0.9 + 0.1), half 0.1: drawing 10% should take the
  // heavy ones about 10x as often (the share of the total weight they hold, 10/11).
  std::vector<float> w(20000);
  for (std::size_t i = 0; i < w.size(); ++i) w[i] = i % 2 ? 1.0f : 0.1f;
  SplitMix64 rng(3);
  const auto s = weightedSampleWithoutReplacement(w, 2000, rng);
  const auto heavy = std::count_if(s.begin(), s.end(), [](std::uint32_t i) { return i % 2 == 1; });
  const double share = static_cast<double>(heavy) / 2000.0;
  EXPECT_GT(share, 0.88);
  EXPECT_LT(share, 0.94);
}

TEST(WeightedSamplingTest, ZeroWeightsAreNotChosenWhilePositiveOnesRemain) {
  std::vector<float> w(100, 0.0f);
  for (std::size_t i = 0; i < 100; i += 4) w[i] = 0.5f;
  SplitMix64 rng(4);
  for (std::uint32_t i : weightedSampleWithoutReplacement(w, 25, rng)) EXPECT_EQ(i % 4, 0u);
}

TEST(WeightedSamplingTest, RejectsNegativeOrNonFiniteWeights) {
  SplitMix64 rng(7);
  EXPECT_THROW(weightedSampleWithoutReplacement({1.0f, -0.5f}, 1, rng), Error);
  EXPECT_THROW(weightedSampleWithoutReplacement({std::numeric_limits<float>::quiet_NaN(), 1.0f}, 1, rng), Error);
  EXPECT_THROW(weightedSampleWithoutReplacement({std::numeric_limits<float>::infinity(), 1.0f}, 1, rng), Error);
}

TEST(WeightedSamplingTest, SmallerSampleIsASubsetOfALargerOneWithTheSameSeed) {
  std::vector<float> w(5000);
  for (std::size_t i = 0; i < w.size(); ++i) w[i] = 0.1f + static_cast<float>(i % 11) / 11.0f;
  SplitMix64 a(5), b(5);
  const auto small = weightedSampleWithoutReplacement(w, 100, a);
  const auto large = weightedSampleWithoutReplacement(w, 800, b);
  EXPECT_TRUE(std::includes(large.begin(), large.end(), small.begin(), small.end()));
}

TEST(WeightedSamplingTest, IsDeterministicForASeed) {
  std::vector<float> w(3000, 1.0f);
  SplitMix64 a(9), b(9), c(10);
  const auto x = weightedSampleWithoutReplacement(w, 300, a);
  EXPECT_EQ(x, weightedSampleWithoutReplacement(w, 300, b));
  EXPECT_NE(x, weightedSampleWithoutReplacement(w, 300, c));
}

TEST(UniformSamplingTest, DrawsDistinctIndicesUniformly) {
  SplitMix64 rng(6);
  std::vector<int> hits(10, 0);
  for (int t = 0; t < 20000; ++t) {
    const auto s = uniformSampleWithoutReplacement(10, 3, rng);
    ASSERT_EQ(s.size(), 3u);
    ASSERT_EQ(std::set<std::uint32_t>(s.begin(), s.end()).size(), 3u);
    for (auto i : s) ++hits[i];
  }
  for (int h : hits) EXPECT_NEAR(h, 6000, 4.0 * std::sqrt(6000.0));
  EXPECT_EQ(uniformSampleWithoutReplacement(5, 9, rng).size(), 5u);
}

TEST(SplitMix64Test, UniformStaysInsideTheOpenInterval) {
  SplitMix64 rng(0);
  double lo = 1, hi = 0;
  for (int i = 0; i < 100000; ++i) {
    const double u = rng.uniform();
    lo = std::min(lo, u);
    hi = std::max(hi, u);
  }
  EXPECT_GT(lo, 0.0);
  EXPECT_LT(hi, 1.0);
  EXPECT_NE(mixSeed(1, 2), mixSeed(1, 3));
  EXPECT_NE(mixSeed(1, 2), mixSeed(2, 2));
}

}  // namespace
}  // namespace pls4d::volume
