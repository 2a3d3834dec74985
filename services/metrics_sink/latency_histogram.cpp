#include "latency_histogram.hpp"

#include <algorithm>
#include <cmath>

namespace pls4d::metrics_sink {
namespace {

constexpr double kMinMs = 0.01, kMaxMs = 1e6, kWidth = 1.01;
const double kLogWidth = std::log(kWidth);
const auto kBuckets = static_cast<std::size_t>(std::ceil(std::log(kMaxMs / kMinMs) / kLogWidth));

}  // namespace

void LatencyHistogram::add(double ms) {
  if (buckets_.empty()) buckets_.assign(kBuckets, 0);
  ++count_;
  if (!(ms >= kMinMs)) {  // also NaN
    ++below_;
    return;
  }
  const auto b = static_cast<std::size_t>(std::log(std::min(ms, kMaxMs) / kMinMs) / kLogWidth);
  ++buckets_[std::min(b, kBuckets - 1)];
}

double LatencyHistogram::percentile(double p) const {
  if (count_ == 0) return 0.0;
  const auto rank = std::max<std::uint64_t>(
      1, static_cast<std::uint64_t>(std::ceil(p / 100.0 * static_cast<double>(count_))));
  std::uint64_t seen = below_;
  if (seen >= rank) return 0.0;
  for (std::size_t b = 0; b < buckets_.size(); ++b) {
    seen += buckets_[b];
    if (seen >= rank) return kMinMs * std::pow(kWidth, static_cast<double>(b) + 0.5);
  }
  return kMaxMs;
}

}  // namespace pls4d::metrics_sink
