#include "pls4d/service/heap_release.hpp"

#include <malloc.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <climits>

namespace pls4d::service {

HeapRelease::HeapRelease(std::size_t mmap_threshold, std::chrono::milliseconds period, std::size_t keep)
    : period_(period) {
  // A fixed threshold also turns glibc's dynamic adjustment off (mallopt(3)).
  if (mmap_threshold > 0 && mmap_threshold <= static_cast<std::size_t>(INT_MAX) &&
      mallopt(M_MMAP_THRESHOLD, static_cast<int>(mmap_threshold)) != 1) {
    spdlog::warn("malloc's mmap threshold not set to {} bytes", mmap_threshold);
  }
  // The top of the heap is given back only past the trim threshold, and grows by the top pad at
  // once: both at `keep`, the pages of one frame's buffers are still there for the next. Setting
  // them ends glibc's dynamic mmap threshold too, which would leave every block over 128 kB a
  // mmap and munmap of its own (page faults again): unless set above, blocks up to `keep` (at
  // most glibc's 32 MB) come from the heap.
  if (keep > 0 && keep <= static_cast<std::size_t>(INT_MAX)) {
    const int heap_blocks = static_cast<int>(std::min<std::size_t>(keep, std::size_t{32} << 20));
    if (mallopt(M_TRIM_THRESHOLD, static_cast<int>(keep)) != 1 || mallopt(M_TOP_PAD, static_cast<int>(keep)) != 1 ||
        (mmap_threshold == 0 && mallopt(M_MMAP_THRESHOLD, heap_blocks) != 1)) {
      spdlog::warn("malloc's trim threshold, top pad and mmap threshold not set for {} bytes kept", keep);
    }
  }
  if (period_.count() > 0) thread_ = std::thread([this] { loop(); });
}

HeapRelease::~HeapRelease() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_one();
  if (thread_.joinable()) thread_.join();
}

std::size_t HeapRelease::releases() const {
  std::lock_guard lock(mutex_);
  return releases_;
}

void HeapRelease::loop() {
  std::unique_lock lock(mutex_);
  while (!wake_.wait_for(lock, period_, [this] { return stop_; })) {
    lock.unlock();
    malloc_trim(0);
    // What the allocator holds, beside RSS: tells a leak (in use grows) from fragmentation.
    if (spdlog::should_log(spdlog::level::debug)) {
      const struct mallinfo2 m = mallinfo2();
      spdlog::debug("heap: {} kB in use, {} kB free in the arenas, {} kB mapped blocks", m.uordblks / 1024,
                    m.fordblks / 1024, m.hblkhd / 1024);
    }
    lock.lock();
    ++releases_;
  }
}

}  // namespace pls4d::service
