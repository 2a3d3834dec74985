#pragma once
#include <algorithm>
#include <cstddef>
#include <exception>
#include <thread>
#include <vector>

namespace pls4d {

// Calls fn(begin, end) on up to `threads` contiguous slices of [0, n): the first on the caller's
// thread, the others on threads of their own; small jobs (under 1024 items a thread) stay on the
// caller's thread. An exception of any slice is rethrown to the caller once every slice is done.
template <class Fn>
void parallelRanges(std::size_t n, int threads, Fn&& fn) {
  const std::size_t t =
      std::max<std::size_t>(1, std::min<std::size_t>(static_cast<std::size_t>(std::max(threads, 1)), n / 1024 + 1));
  if (t == 1) {
    fn(std::size_t{0}, n);
    return;
  }
  const std::size_t step = (n + t - 1) / t;
  std::vector<std::exception_ptr> failed(t);
  auto slice = [&fn, &failed, n, step](std::size_t k) {
    try {
      fn(k * step, std::min(n, (k + 1) * step));
    } catch (...) {
      failed[k] = std::current_exception();
    }
  };
  std::vector<std::thread> pool;
  for (std::size_t k = 1; k * step < n; ++k) pool.emplace_back(slice, k);
  slice(0);
  for (auto& th : pool) th.join();
  for (const auto& e : failed) {
    if (e) std::rethrow_exception(e);
  }
}

}  // namespace pls4d
