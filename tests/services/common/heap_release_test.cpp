// HeapRelease gives freed heap back to the system: blocks freed inside glibc's arena stay in the
// process's RSS until malloc_trim, which it calls every period.
#include "pls4d/service/heap_release.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <thread>
#include <vector>

namespace pls4d::service {
namespace {

long rssKb() {
  std::ifstream statm("/proc/self/statm");
  long size = 0, resident = 0;
  statm >> size >> resident;
  return resident * (sysconf(_SC_PAGESIZE) / 1024);
}

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kOwnAllocator = true;  // ASan's malloc: nothing for malloc_trim to do
#else
constexpr bool kOwnAllocator = false;
#endif

TEST(HeapReleaseTest, FreedArenaBlocksLeaveTheRssWithinAPeriod) {
  if (kOwnAllocator) GTEST_SKIP() << "the sanitizer's allocator ignores malloc_trim";
  // 32 MB of 64 KB blocks (below any mmap threshold: they live in the arena), each followed by
  // a small block that stays, so that freeing them leaves holes that free() cannot give back.
  std::vector<char*> blocks, pins;
  for (int i = 0; i < 512; ++i) {
    blocks.push_back(static_cast<char*>(std::malloc(64 * 1024)));
    std::memset(blocks.back(), 1, 64 * 1024);
    pins.push_back(static_cast<char*>(std::malloc(64)));
    std::memset(pins.back(), 1, 64);
  }
  for (auto* b : blocks) std::free(b);
  const long kept = rssKb();
  {
    HeapRelease release(0, std::chrono::milliseconds(20));
    for (int i = 0; i < 100 && release.releases() < 2; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    EXPECT_GE(release.releases(), 2u);
  }
  const long after = rssKb();
  EXPECT_LT(after, kept - 16 * 1024) << "RSS " << kept << " kB before the release, " << after << " kB after";
  for (auto* p : pins) std::free(p);
}

TEST(HeapReleaseTest, PeriodZeroNeverReleases) {
  HeapRelease release(0, std::chrono::milliseconds(0));
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_EQ(release.releases(), 0u);
}

}  // namespace
}  // namespace pls4d::service
