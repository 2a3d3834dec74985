#pragma once
#include <cstdint>
#include <vector>

namespace pls4d::metrics_sink {

// Percentiles of a stream of latencies in fixed memory: a sink runs for days (864k frames a day
// at 10 Hz), and keeping every value made its memory grow with every frame. Buckets are
// logarithmic, 1% wide, from 0.01 ms to 10^6 ms (1853 counters, 7.4 kB); a percentile is its
// bucket's geometric centre, so within 0.5% of the exact nearest-rank value. Values below the
// range (including negative ones, clock skew across hosts) count as 0, above it as 10^6 ms.
class LatencyHistogram {
 public:
  void add(double ms);
  std::uint64_t count() const { return count_; }
  // p-th percentile (0..100, nearest rank) of the values added; 0 when none.
  double percentile(double p) const;

 private:
  std::vector<std::uint32_t> buckets_;  // sized on the first add
  std::uint64_t count_ = 0, below_ = 0;
};

}  // namespace pls4d::metrics_sink
