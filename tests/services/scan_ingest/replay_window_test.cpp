#include <gtest/gtest.h>

#include "replay_window.hpp"

namespace pls4d::scan_ingest {
namespace {

using Clock = ReplayWindow::Clock;
using std::chrono::milliseconds;

TrackerProgress tracker(std::optional<FrameIndex> finished) { return {true, finished}; }

TEST(ReplayWindowTest, SendsUpToTheWindowAheadOfTheLastFinishedFrame) {
  ReplayWindow window(3, milliseconds(1000));
  const auto t = Clock::now();
  // Nothing finished yet: frames 0, 1, 2 may go, frame 3 would be the fourth in flight.
  EXPECT_TRUE(window.allows(0, tracker(std::nullopt), t));
  EXPECT_TRUE(window.allows(2, tracker(std::nullopt), t));
  EXPECT_FALSE(window.allows(3, tracker(std::nullopt), t));
  // Frame 0 finished: 1 and 2 in flight, so 3 may go, 4 not.
  EXPECT_TRUE(window.allows(3, tracker(0), t));
  EXPECT_FALSE(window.allows(4, tracker(0), t));
  // A newer finished frame counts the frames before it as done (skipped or dropped ones too).
  EXPECT_TRUE(window.allows(7, tracker(4), t));
  EXPECT_FALSE(window.allows(8, tracker(4), t));
  EXPECT_EQ(window.forced(), 0u);
}

TEST(ReplayWindowTest, AnOlderReportDoesNotShrinkTheProgress) {
  ReplayWindow window(2, milliseconds(1000));
  const auto t = Clock::now();
  EXPECT_TRUE(window.allows(6, tracker(4), t));
  // A second tracker (or a late status) still at frame 1: frame 4 remains finished.
  EXPECT_TRUE(window.allows(6, tracker(1), t));
  EXPECT_FALSE(window.allows(7, tracker(1), t));
}

TEST(ReplayWindowTest, AFullWindowGoesOnAfterTheWaitWithoutProgressAndCountsIt) {
  ReplayWindow window(2, milliseconds(500));
  const auto t = Clock::now();
  EXPECT_FALSE(window.allows(2, tracker(std::nullopt), t));
  EXPECT_FALSE(window.allows(2, tracker(std::nullopt), t + milliseconds(499)));
  EXPECT_TRUE(window.allows(2, tracker(std::nullopt), t + milliseconds(500)));
  EXPECT_EQ(window.forced(), 1u);
  // The next frame waits again from its own first try.
  EXPECT_FALSE(window.allows(3, tracker(std::nullopt), t + milliseconds(600)));
  EXPECT_TRUE(window.allows(3, tracker(std::nullopt), t + milliseconds(1100)));
  EXPECT_EQ(window.forced(), 2u);
}

TEST(ReplayWindowTest, ProgressRestartsTheWait) {
  ReplayWindow window(2, milliseconds(500));
  const auto t = Clock::now();
  EXPECT_FALSE(window.allows(4, tracker(0), t));
  // Frame 1 finished at 400 ms: still full (2, 3 in flight), and the wait starts again.
  EXPECT_FALSE(window.allows(4, tracker(1), t + milliseconds(400)));
  EXPECT_FALSE(window.allows(4, tracker(1), t + milliseconds(800)));
  EXPECT_TRUE(window.allows(4, tracker(1), t + milliseconds(900)));
  EXPECT_EQ(window.forced(), 1u);
}

TEST(ReplayWindowTest, ATrackerGoneAfterItWasSeenIsNoProgress) {
  ReplayWindow window(2, milliseconds(500));
  const auto t = Clock::now();
  EXPECT_TRUE(window.allows(2, tracker(0), t));
  // Killed and not yet back: the window holds instead of opening, up to the wait.
  EXPECT_FALSE(window.allows(3, TrackerProgress{}, t));
  EXPECT_FALSE(window.allows(3, TrackerProgress{}, t + milliseconds(499)));
  // Back, and it finished frame 1: frame 3 may go.
  EXPECT_TRUE(window.allows(3, tracker(1), t + milliseconds(499)));
  EXPECT_EQ(window.forced(), 0u);
}

TEST(ReplayWindowTest, AResumedReplayCountsTheFramesBeforeItsFirstAsDone) {
  ReplayWindow window(2, milliseconds(500), 10);
  const auto t = Clock::now();
  EXPECT_TRUE(window.allows(10, tracker(std::nullopt), t));
  EXPECT_TRUE(window.allows(11, tracker(std::nullopt), t));
  EXPECT_FALSE(window.allows(12, tracker(std::nullopt), t));
  EXPECT_TRUE(window.allows(12, tracker(10), t));
}

TEST(ReplayWindowTest, WithoutALiveTrackerOrWithWindowZeroNothingIsHeld) {
  ReplayWindow window(2, milliseconds(500));
  const auto t = Clock::now();
  EXPECT_TRUE(window.allows(100, TrackerProgress{}, t));
  ReplayWindow off(0, milliseconds(500));
  EXPECT_TRUE(off.allows(100, tracker(std::nullopt), t));
  EXPECT_EQ(window.forced() + off.forced(), 0u);
}

}  // namespace
}  // namespace pls4d::scan_ingest
