#pragma once
#include <cstddef>
#include <vector>

namespace pls4d::metrics::detail {

// numpy's np.sum / np.mean of a float64 array: pairwise summation with eight partial sums.
// Summing in the same order makes our means bit-identical to the reference evaluators'.
inline double numpySum(const double* a, std::size_t n) {
  if (n < 8) {
    double res = 0.0;
    for (std::size_t i = 0; i < n; ++i) res += a[i];
    return res;
  }
  if (n <= 128) {
    double r[8];
    for (std::size_t j = 0; j < 8; ++j) r[j] = a[j];
    std::size_t i = 8;
    for (; i < n - n % 8; i += 8)
      for (std::size_t j = 0; j < 8; ++j) r[j] += a[i + j];
    double res = ((r[0] + r[1]) + (r[2] + r[3])) + ((r[4] + r[5]) + (r[6] + r[7]));
    for (; i < n; ++i) res += a[i];
    return res;
  }
  std::size_t n2 = n / 2;
  n2 -= n2 % 8;
  return numpySum(a, n2) + numpySum(a + n2, n - n2);
}
inline double numpySum(const std::vector<double>& a) { return numpySum(a.data(), a.size()); }
inline double numpyMean(const std::vector<double>& a) {
  return numpySum(a) / static_cast<double>(a.size());
}

}  // namespace pls4d::metrics::detail
