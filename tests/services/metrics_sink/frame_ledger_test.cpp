// metrics_sink's account of received and lost frames, driven by hand-made time points.
#include <gtest/gtest.h>

#include "frame_ledger.hpp"

namespace pls4d::metrics_sink {
namespace {

using std::chrono::milliseconds;
using Clock = FrameLedger::Clock;
const Clock::time_point t0{};

TEST(FrameLedgerTest, AGapIsLostOnlyAfterTheTimeout) {
  FrameLedger ledger(milliseconds(1000));
  ledger.received("00", 0, t0);
  ledger.received("00", 2, t0 + milliseconds(100));  // frame 1 is missing from here on
  EXPECT_TRUE(ledger.declareLost(t0 + milliseconds(1099)).empty());
  const auto lost = ledger.declareLost(t0 + milliseconds(1100));
  ASSERT_EQ(lost.size(), 1u);
  EXPECT_EQ(lost[0].sequence, "00");
  EXPECT_EQ(lost[0].frame, 1u);
  EXPECT_TRUE(ledger.declareLost(t0 + milliseconds(5000)).empty()) << "reported twice";
  EXPECT_EQ(ledger.lost("00"), (std::vector<FrameIndex>{1}));
  EXPECT_EQ(ledger.receivedCount(), 2u);
  EXPECT_EQ(ledger.lostCount(), 1u);
}

TEST(FrameLedgerTest, ALateFrameIsNotLost) {
  FrameLedger ledger(milliseconds(1000));
  ledger.received("00", 0, t0);
  ledger.received("00", 3, t0);
  ledger.received("00", 1, t0 + milliseconds(500));
  const auto lost = ledger.declareLost(t0 + milliseconds(2000));
  ASSERT_EQ(lost.size(), 1u);
  EXPECT_EQ(lost[0].frame, 2u);
  ledger.received("00", 2, t0 + milliseconds(2500));  // later still: no longer lost
  EXPECT_TRUE(ledger.lost("00").empty());
  EXPECT_EQ(ledger.receivedCount(), 4u);
}

TEST(FrameLedgerTest, AMissingFirstFrameAndSequencesApart) {
  FrameLedger ledger(milliseconds(10));
  ledger.received("01", 2, t0);  // frames 0 and 1 of 01 never came
  ledger.received("00", 0, t0);
  ledger.received("00", 0, t0);  // a duplicate counts once
  EXPECT_EQ(ledger.declareLost(t0 + milliseconds(10)).size(), 2u);
  EXPECT_EQ(ledger.lost("01"), (std::vector<FrameIndex>{0, 1}));
  EXPECT_TRUE(ledger.lost("00").empty());
  EXPECT_EQ(ledger.receivedCount(), 2u);
}

TEST(FrameLedgerTest, TheTailIsGivenUpAfterSilence) {
  FrameLedger ledger(milliseconds(1000));
  EXPECT_FALSE(ledger.giveUpTail(5, t0 + milliseconds(9000))) << "nothing received yet: keep waiting";
  ledger.received("00", 0, t0);
  ledger.received("00", 1, t0);
  EXPECT_FALSE(ledger.giveUpTail(5, t0 + milliseconds(999)));
  EXPECT_TRUE(ledger.giveUpTail(5, t0 + milliseconds(1000)));
  EXPECT_EQ(ledger.tailLost(), 3u);
  EXPECT_EQ(ledger.receivedCount() + ledger.lostCount(), 5u);
}

TEST(FrameLedgerTest, UnscoredFramesAreReportedButStillCountAsReceived) {
  FrameLedger ledger(milliseconds(1000));
  ledger.received("00", 0, t0);
  ledger.received("00", 1, t0);
  ledger.unscored("00", 1);
  EXPECT_EQ(ledger.receivedCount(), 2u);  // --frames still ends at the right count
  EXPECT_EQ(ledger.lostCount(), 0u);
  EXPECT_EQ(ledger.unscoredCount(), 1u);
  EXPECT_EQ(ledger.notScored("00"), (std::vector<FrameIndex>{1}));
}

}  // namespace
}  // namespace pls4d::metrics_sink
