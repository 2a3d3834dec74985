#pragma once
// HeapRelease: gives the memory a service freed back to the system, so that its RSS stays flat
// over a long run. Each scan moves buffers of a few MB through glibc's malloc; left alone, glibc
// raises its mmap threshold to the largest block freed so far and then keeps such blocks in its
// arenas, and it returns free pages inside an arena only when asked (malloc_trim). Measured in
// scripts/soak (4 x 1000 frames): RSS grew 2-12% from frame 100 to 1000 without this while the
// heap in use (heaptrack) stayed flat; with it, at most +2.3%.
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <mutex>
#include <thread>

namespace pls4d::service {

class HeapRelease {
 public:
  // Blocks of at least mmap_threshold bytes are mapped and unmapped on their own (0 keeps glibc's
  // dynamic threshold); every period, free arena pages go back to the system (0: never).
  HeapRelease(std::size_t mmap_threshold, std::chrono::milliseconds period);
  ~HeapRelease();
  HeapRelease(const HeapRelease&) = delete;
  HeapRelease& operator=(const HeapRelease&) = delete;
  std::size_t releases() const;

 private:
  void loop();
  std::chrono::milliseconds period_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  bool stop_ = false;
  std::size_t releases_ = 0;
  std::thread thread_;
};

}  // namespace pls4d::service
