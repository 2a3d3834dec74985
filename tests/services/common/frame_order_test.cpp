// FrameOrder: a stage's turn for each frame, driven by hand-made waits (no sleeping).
#include "pls4d/service/frame_order.hpp"

#include <chrono>

#include <gtest/gtest.h>

namespace pls4d::service {
namespace {

using std::chrono::milliseconds;

TEST(FrameOrderTest, TheNextFrameANewSequenceAndTheFirstFrameGoAtOnce) {
  FrameOrder order(milliseconds(500));
  EXPECT_EQ(order.turn({"00", 7, 700}, milliseconds(0)), FrameTurn::kNow);  // nothing seen yet
  order.passed({"00", 7, 700});
  EXPECT_EQ(order.turn({"00", 8, 800}, milliseconds(0)), FrameTurn::kNow);
  EXPECT_EQ(order.turn({"01", 0, 900}, milliseconds(0)), FrameTurn::kNow);
  // The same sequence replayed again from its start: newer stamps.
  EXPECT_EQ(order.turn({"00", 0, 5000}, milliseconds(0)), FrameTurn::kNow);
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
  // Another sequence's frame numbers are not compared.
  EXPECT_EQ(order.turn({"01", 3, 300}, milliseconds(0)), FrameTurn::kNow);
}

}  // namespace
}  // namespace pls4d::service
