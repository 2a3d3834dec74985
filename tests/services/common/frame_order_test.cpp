// FrameOrder: a stage's turn for each frame, driven by hand-made waits (no sleeping).
#include "pls4d/service/frame_order.hpp"

#include <chrono>
#include <vector>

#include <gtest/gtest.h>

namespace pls4d::service {
namespace {

using std::chrono::milliseconds;

TEST(FrameOrderTest, TheNextFrameAndFrameZeroOfANewSequenceOrReplayGoAtOnce) {
  FrameOrder order(milliseconds(500));
  EXPECT_EQ(order.turn({"00", 0, 100}, milliseconds(0)), FrameTurn::kNow);  // nothing seen yet
  order.passed({"00", 0, 100});
  EXPECT_EQ(order.turn({"00", 1, 200}, milliseconds(0)), FrameTurn::kNow);
  EXPECT_EQ(order.turn({"01", 0, 900}, milliseconds(0)), FrameTurn::kNow);
  // The same sequence replayed again from its start: newer stamps.
  EXPECT_EQ(order.turn({"00", 0, 5000}, milliseconds(0)), FrameTurn::kNow);
}

TEST(FrameOrderTest, ANewSequenceThatStartsPastFrameZeroWaitsForItsFirstFramesUnlessItsWindowSaysNone) {
  // A sampler restarted just after sequence 01 began may be handed 01/4 before 01/0-3.
  FrameOrder order(milliseconds(500), LoggedFrame{"00", 29, 2900});
  EXPECT_EQ(order.turn({"01", 4, 3400}, milliseconds(0)), FrameTurn::kWait);
  EXPECT_EQ(order.turn({"01", 4, 3400}, milliseconds(500)), FrameTurn::kNow);  // a replay from frame 4
  // At the tracker the volume's window tells: built from frame 4 alone, nothing before it came.
  const std::vector<FrameIndex> alone{4}, with_past{4, 3, 2, 1};
  EXPECT_EQ(order.turn({"01", 4, 3400}, milliseconds(0), &alone), FrameTurn::kNow);
  EXPECT_EQ(order.turn({"01", 4, 3400}, milliseconds(0), &with_past), FrameTurn::kWait);
}

TEST(FrameOrderTest, AFrameLostUpstreamIsWaitedForOnlyWhereItsSuccessorsWindowNamesIt) {
  FrameOrder order(milliseconds(500), LoggedFrame{"00", 19, 1900});
  // The sampler never had 20 (dropped upstream): 21's window starts afresh at 21.
  const std::vector<FrameIndex> afresh{21}, skipped_volume{};
  EXPECT_EQ(order.turn({"00", 21, 2100}, milliseconds(0), &afresh), FrameTurn::kNow);
  // A skipped scan's volume names no window: waited for as without one.
  EXPECT_EQ(order.turn({"00", 21, 2100}, milliseconds(0), &skipped_volume), FrameTurn::kWait);
  // The sampler sent 20 (it is in 21's window): it may still come.
  const std::vector<FrameIndex> window{21, 20, 19, 18};
  EXPECT_EQ(order.turn({"00", 21, 2100}, milliseconds(100), &window), FrameTurn::kWait);
}

TEST(FrameOrderTest, AFrameThatSkipsAheadWaitsForTheOnesBeforeItUpToTheTimeout) {
  // What a restarted sampler was sent: its log ends at 15, then 18 came before 16 and 17.
  FrameOrder order(milliseconds(500), LoggedFrame{"00", 15, 1500});
  EXPECT_EQ(order.turn({"00", 18, 1800}, milliseconds(0)), FrameTurn::kWait);
  EXPECT_EQ(order.turn({"00", 18, 1800}, milliseconds(499)), FrameTurn::kWait);
  EXPECT_EQ(order.turn({"00", 16, 1600}, milliseconds(0)), FrameTurn::kNow);
  order.passed({"00", 16, 1600});
  EXPECT_EQ(order.turn({"00", 18, 1800}, milliseconds(100)), FrameTurn::kWait);  // 17 still to come
  order.passed({"00", 17, 1700});
  EXPECT_EQ(order.turn({"00", 18, 1800}, milliseconds(0)), FrameTurn::kNow);
  // A frame really lost upstream costs one timeout, not the stream.
  order.passed({"00", 18, 1800});
  EXPECT_EQ(order.turn({"00", 20, 2000}, milliseconds(500)), FrameTurn::kNow);
  FrameOrder never(milliseconds(0), LoggedFrame{"00", 15, 1500});
  EXPECT_EQ(never.turn({"00", 18, 1800}, milliseconds(0)), FrameTurn::kNow);
}

TEST(FrameOrderTest, AFrameItsStreamHasPassedIsLateAndDoesNotMoveTheStreamBack) {
  FrameOrder order(milliseconds(500));
  order.passed({"00", 18, 1800});
  EXPECT_EQ(order.turn({"00", 16, 1600}, milliseconds(0)), FrameTurn::kLate);
  EXPECT_EQ(order.turn({"00", 18, 1800}, milliseconds(0)), FrameTurn::kLate);  // again
  order.passed({"00", 16, 1600});  // passed on as late
  ASSERT_TRUE(order.last());
  EXPECT_EQ(order.last()->frame, 18u);
  EXPECT_EQ(order.turn({"00", 19, 1900}, milliseconds(0)), FrameTurn::kNow);
  // Another sequence's frame numbers are not compared (only its own start is waited for).
  EXPECT_EQ(order.turn({"01", 0, 300}, milliseconds(0)), FrameTurn::kNow);
}

TEST(FrameOrderTest, ARestartedServiceTakesItsTurnFromTheNewestFrameOfItsLogNotTheLastLogged) {
  // The tracker tracked 18 after waiting, then passed late 16 on skipped, then was killed.
  FrameLog log;
  log.markDone({"00", 15, 1500});
  log.markDone({"00", 18, 1800});
  log.markDone({"00", 16, 1600});
  EXPECT_EQ(log.last()->frame, 16u);
  ASSERT_TRUE(log.newest());
  EXPECT_EQ(log.newest()->frame, 18u);
  FrameOrder order(milliseconds(500), log.newest());
  EXPECT_EQ(order.turn({"00", 17, 1700}, milliseconds(0)), FrameTurn::kLate);  // not tracked after 18
  EXPECT_EQ(order.turn({"00", 19, 1900}, milliseconds(0)), FrameTurn::kNow);  // not held for 17-18
}

}  // namespace
}  // namespace pls4d::service
