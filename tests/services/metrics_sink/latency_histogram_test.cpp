#include "latency_histogram.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace pls4d::metrics_sink {
namespace {

double exactPercentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  const auto rank = static_cast<std::size_t>(std::ceil(p / 100.0 * static_cast<double>(v.size())));
  return v[std::min(v.size() - 1, rank == 0 ? 0 : rank - 1)];
}

TEST(LatencyHistogramTest, PercentilesAreWithinHalfAPercentOfTheExactOnes) {
  std::mt19937 rng(3);
  std::lognormal_distribution<double> latency(std::log(150.0), 0.8);  // ms: 20 ms to seconds
  LatencyHistogram h;
  std::vector<double> all;
  for (int i = 0; i < 20000; ++i) {
    const double ms = latency(rng);
    h.add(ms);
    all.push_back(ms);
  }
  EXPECT_EQ(h.count(), all.size());
  for (double p : {1.0, 50.0, 90.0, 99.0, 100.0}) {
    const double exact = exactPercentile(all, p);
    EXPECT_NEAR(h.percentile(p), exact, 0.005 * exact) << "p" << p;
  }
}

TEST(LatencyHistogramTest, EmptyTinyNegativeAndHugeValues) {
  LatencyHistogram h;
  EXPECT_EQ(h.percentile(50), 0.0);
  h.add(-3.0);  // clock skew across hosts
  h.add(0.0);
  h.add(1e9);
  EXPECT_EQ(h.percentile(50), 0.0);
  EXPECT_NEAR(h.percentile(100), 1e6, 0.01e6);
  h.add(std::nan(""));
  EXPECT_EQ(h.count(), 4u);
}

TEST(LatencyHistogramTest, OneValueIsItsOwnPercentiles) {
  LatencyHistogram h;
  h.add(42.0);
  for (double p : {0.0, 50.0, 100.0}) EXPECT_NEAR(h.percentile(p), 42.0, 0.21);
}

}  // namespace
}  // namespace pls4d::metrics_sink
