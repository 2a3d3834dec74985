#pragma once
#include <algorithm>
#include <cstddef>
#include <thread>
#include <vector>

namespace pls4d {

// Calls fn(begin, end) on up to `threads` contiguous slices of [0, n), one thread each; small
// jobs (under 1024 items a thread) stay on the caller's thread.
template <class Fn>
void parallelRanges(std::size_t n, int threads, Fn&& fn) {
  const std::size_t t =
      std::max<std::size_t>(1, std::min<std::size_t>(static_cast<std::size_t>(std::max(threads, 1)), n / 1024 + 1));
  if (t == 1) {
    fn(std::size_t{0}, n);
    return;
  }
  std::vector<std::thread> pool;
  const std::size_t step = (n + t - 1) / t;
  for (std::size_t b = 0; b < n; b += step) {
    pool.emplace_back([&fn, b, e = std::min(n, b + step)] { fn(b, e); });
  }
  for (auto& th : pool) th.join();
}

}  // namespace pls4d
