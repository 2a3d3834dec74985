#include "pls4d/core/parallel_ranges.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

namespace pls4d {

// The slices cover [0, n) once, in contiguous pieces, the first on the caller's thread.
TEST(ParallelRangesTest, SlicesCoverTheRangeOnceAndTheFirstRunsOnTheCaller) {
  for (const std::size_t n : {std::size_t{0}, std::size_t{1}, std::size_t{1023}, std::size_t{5000}, std::size_t{100001}}) {
    for (const int threads : {1, 2, 3, 8}) {
      SCOPED_TRACE(std::to_string(n) + " items, " + std::to_string(threads) + " threads");
      std::vector<int> seen(n, 0);
      std::mutex m;
      std::vector<std::pair<std::size_t, std::thread::id>> slices;
      parallelRanges(n, threads, [&](std::size_t begin, std::size_t end) {
        for (std::size_t i = begin; i < end; ++i) ++seen[i];
        std::lock_guard<std::mutex> lock(m);
        slices.emplace_back(begin, std::this_thread::get_id());
      });
      for (std::size_t i = 0; i < n; ++i) {
        ASSERT_EQ(seen[i], 1) << "item " << i;
      }
      std::size_t expected = n < 1024 ? 1 : std::min<std::size_t>(static_cast<std::size_t>(threads), n / 1024 + 1);
      EXPECT_EQ(slices.size(), expected);
      for (const auto& [begin, id] : slices) {
        if (begin == 0) {
          EXPECT_EQ(id, std::this_thread::get_id());
        } else {
          EXPECT_NE(id, std::this_thread::get_id());
        }
      }
    }
  }
}

// A throw in any slice reaches the caller, after every other slice has finished (they hold
// references into the caller's frame).
TEST(ParallelRangesTest, AThrowReachesTheCallerAfterTheOtherSlicesFinish) {
  for (const std::size_t thrower : {std::size_t{0}, std::size_t{1}}) {
    std::atomic<int> finished{0};
    EXPECT_THROW(parallelRanges(4096, 2,
                                [&](std::size_t begin, std::size_t) {
                                  if ((begin == 0) == (thrower == 0)) throw std::runtime_error("slice failed");
                                  std::this_thread::sleep_for(std::chrono::milliseconds(20));
                                  ++finished;
                                }),
                 std::runtime_error);
    EXPECT_EQ(finished.load(), 1);
  }
}

}  // namespace pls4d
