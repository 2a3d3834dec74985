// HeapRelease gives freed heap back to the system: blocks freed inside glibc's arena stay in the
// process's RSS until malloc_trim, which it calls every period.
#include "pls4d/service/heap_release.hpp"

#include <gtest/gtest.h>
#include <malloc.h>
#include <unistd.h>

#include <cstdint>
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

// Heap pages freed at the top of the heap: handed back at once by default (and faulted in
// again by the next frame's buffers), still mapped with `keep`.
TEST(HeapReleaseTest, KeepHoldsFreedTopOfHeapPagesUntilTheRelease) {
  if (kOwnAllocator) GTEST_SKIP() << "the sanitizer's allocator has no heap top to keep";
  mallopt(M_MMAP_THRESHOLD, 64 << 20);  // the 16 MB block below comes from the heap, not a mapping
  constexpr std::size_t kBlock = 16 << 20;
  const auto stillMappedAfterFree = [] {
    char* block = static_cast<char*>(std::malloc(kBlock));
    std::memset(block, 1, kBlock);
    const auto end = reinterpret_cast<std::uintptr_t>(block) + kBlock;
    std::free(block);
    return reinterpret_cast<std::uintptr_t>(sbrk(0)) >= end;  // the heap still ends past the block
  };
  EXPECT_FALSE(stillMappedAfterFree());  // glibc's own trim threshold: 128 kB
  HeapRelease keep(0, std::chrono::milliseconds(0), 32 << 20);
  EXPECT_TRUE(stillMappedAfterFree());
}

// Keeping the heap ends glibc's dynamic mmap threshold; blocks of a few MB must still come from
// the heap, not from a mapping of their own that is faulted in again at every allocation.
TEST(HeapReleaseTest, KeepServesScanSizedBlocksFromTheHeap) {
  if (kOwnAllocator) GTEST_SKIP() << "the sanitizer's allocator has no heap";
  HeapRelease keep(0, std::chrono::milliseconds(0), 64 << 20);
  const auto before = mallinfo2();
  char* block = static_cast<char*>(std::malloc(4 << 20));
  std::memset(block, 1, 4 << 20);
  EXPECT_EQ(mallinfo2().hblkhd, before.hblkhd);  // no new mapped block
  std::free(block);
}

TEST(HeapReleaseTest, PeriodZeroNeverReleases) {
  HeapRelease release(0, std::chrono::milliseconds(0));
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_EQ(release.releases(), 0u);
}

}  // namespace
}  // namespace pls4d::service
