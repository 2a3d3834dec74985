#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <thread>

#include <gtest/gtest.h>

#include "pls4d/service/shutdown.hpp"

namespace pls4d::service {
namespace {

TEST(ShutdownWatcherTest, SigtermRunsTheCallbackOnce) {
  ShutdownWatcher watcher;
  std::atomic<int> calls{0};
  watcher.onShutdown([&] { ++calls; });
  EXPECT_FALSE(watcher.requested());
  ASSERT_EQ(kill(getpid(), SIGTERM), 0);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (calls == 0 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  EXPECT_EQ(calls, 1);
  EXPECT_TRUE(watcher.requested());
  EXPECT_EQ(watcher.signal(), SIGTERM);
}

TEST(ShutdownWatcherTest, LateCallbackRunsAtOnceAfterASignal) {
  ShutdownWatcher watcher;
  ASSERT_EQ(kill(getpid(), SIGINT), 0);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (!watcher.requested() && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  bool called = false;
  watcher.onShutdown([&] { called = true; });
  EXPECT_TRUE(called);
}

TEST(ShutdownWatcherTest, DestroysCleanlyWithoutASignal) {
  auto watcher = std::make_unique<ShutdownWatcher>();
  watcher.reset();
  SUCCEED();
}

}  // namespace
}  // namespace pls4d::service
