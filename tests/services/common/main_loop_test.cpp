#include <signal.h>
#include <unistd.h>

#include <thread>

#include <gtest/gtest.h>

#include "pls4d/core/error.hpp"
#include "pls4d/service/main_loop.hpp"
#include "pls4d/transport/environment.hpp"

namespace pls4d::service {
namespace {

constexpr std::uint32_t kTestDomain = 17;

TEST(MainLoopTest, SigtermEndsTheLoopWithExitCodeZero) {
  ShutdownWatcher watcher;  // first: later threads (DDS) inherit the blocked signals
  transport::prepareTransport();
  transport::Participant participant(kTestDomain);
  transport::WaitSet waitset(participant);
  std::thread killer([] {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    kill(getpid(), SIGTERM);
  });
  const auto start = std::chrono::steady_clock::now();
  const int rc = runMainLoop(watcher, waitset, [] { return true; }, std::chrono::seconds(30));
  killer.join();
  EXPECT_EQ(rc, 0);
  EXPECT_TRUE(watcher.requested());
  // Woken by the guard condition, not by the 30 s period.
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(10));
}

TEST(MainLoopTest, StopsWhenTheHandlerSaysSo) {
  ShutdownWatcher watcher;
  transport::prepareTransport();
  transport::Participant participant(kTestDomain);
  transport::WaitSet waitset(participant);
  int wakes = 0;
  const int rc = runMainLoop(watcher, waitset, [&] { return ++wakes < 3; }, std::chrono::milliseconds(1));
  EXPECT_EQ(rc, 0);
  EXPECT_EQ(wakes, 3);
}

TEST(MainLoopTest, ErrorInTheHandlerGivesExitCodeTwo) {
  ShutdownWatcher watcher;
  transport::prepareTransport();
  transport::Participant participant(kTestDomain);
  transport::WaitSet waitset(participant);
  const int rc = runMainLoop(
      watcher, waitset, []() -> bool { throw Error(ErrorCode::kFormat, "topic", "bad sample"); },
      std::chrono::milliseconds(1));
  EXPECT_EQ(rc, 2);
}

}  // namespace
}  // namespace pls4d::service
