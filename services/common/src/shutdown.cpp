#include "pls4d/service/shutdown.hpp"

#include <pthread.h>
#include <signal.h>

#include <spdlog/spdlog.h>

namespace pls4d::service {
namespace {

sigset_t shutdownSignals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  return set;
}

}  // namespace

ShutdownWatcher::ShutdownWatcher() {
  const sigset_t set = shutdownSignals();
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  thread_ = std::thread([this] { run(); });
}

ShutdownWatcher::~ShutdownWatcher() {
  stopping_ = true;
  // Wake sigwait() with a signal aimed at the watcher thread only.
  pthread_kill(thread_.native_handle(), SIGTERM);
  thread_.join();
}

void ShutdownWatcher::run() {
  const sigset_t set = shutdownSignals();
  int sig = 0;
  if (sigwait(&set, &sig) != 0 || stopping_) return;
  signal_ = sig;
  spdlog::info("signal {} received: shutting down", sig);
  // Under the lock, so that onShutdown({}) returns only once a running callback is done.
  std::lock_guard<std::mutex> lock(mutex_);
  requested_ = true;
  if (callback_) callback_();
}

void ShutdownWatcher::onShutdown(std::function<void()> callback) {
  bool already = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    callback_ = callback;
    already = requested_;
  }
  if (already && callback) callback();
}

}  // namespace pls4d::service
