#pragma once
// HeapRelease: gives the memory a service freed back to the system, so that its RSS stays flat
// over a long run. Each scan moves buffers of a few MB through glibc's malloc, which keeps freed
// blocks in its arenas and returns their pages only when asked (malloc_trim): measured in
// scripts/soak (4 x 1000 frames), RSS grew 2-12% from frame 100 to 1000 while the heap in use
// (heaptrack) stayed flat. Once a second costs nothing measurable. A fixed mmap threshold would
// also stop glibc's own growth, but makes every scan buffer a mmap and munmap: on real scans the
// sampler 1.8x and the tracker 2.3x slower, so it is off by default.
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <mutex>
#include <thread>

namespace pls4d::service {

class HeapRelease {
 public:
  // Blocks of at least mmap_threshold bytes are mapped and unmapped on their own (0 keeps glibc's
  // dynamic threshold); every period, free arena pages go back to the system (0: never). Between
  // those, up to `keep` bytes of free heap stay mapped (0 keeps glibc's trim at each free): a
  // process that frees and allocates the same few MB each frame then stops page-faulting them in
  // again every frame.
  HeapRelease(std::size_t mmap_threshold, std::chrono::milliseconds period, std::size_t keep = 0);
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
