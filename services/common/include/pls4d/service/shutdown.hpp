#pragma once
#include <atomic>
#include <functional>
#include <mutex>
#include <thread>

namespace pls4d::service {

// Turns SIGINT/SIGTERM into a callback run on an ordinary thread (so it may call DDS, which a
// signal handler may not): construct first in main(), before any other thread starts, so every
// thread inherits the blocked signal mask; a dedicated thread waits in sigwait().
class ShutdownWatcher {
 public:
  ShutdownWatcher();
  ~ShutdownWatcher();
  ShutdownWatcher(const ShutdownWatcher&) = delete;
  ShutdownWatcher& operator=(const ShutdownWatcher&) = delete;

  // Called once, on the watcher thread, when a signal arrives (immediately if one already did).
  void onShutdown(std::function<void()> callback);
  bool requested() const { return requested_; }
  // The signal that arrived (0 if none), for the exit message.
  int signal() const { return signal_; }

 private:
  void run();
  std::atomic<bool> requested_{false};
  std::atomic<bool> stopping_{false};
  std::atomic<int> signal_{0};
  std::mutex mutex_;
  std::function<void()> callback_;
  std::thread thread_;
};

}  // namespace pls4d::service
