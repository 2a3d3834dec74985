// Where a (restarted) replay of several sequences begins.
#include "replay_start.hpp"

#include <gtest/gtest.h>

namespace pls4d::scan_ingest {
namespace {

const std::vector<std::pair<SequenceId, std::size_t>> kStream = {{"00", 10}, {"07", 10}, {"10", 5}};

TEST(ReplayStartTest, AFreshReplayStartsAtTheFirstFrameOfTheFirstSequence) {
  const ReplayStart s = replayStart(kStream, std::nullopt);
  EXPECT_EQ(s.sequence, 0u);
  EXPECT_EQ(s.frame, 0u);
  EXPECT_FALSE(s.resend);
}

TEST(ReplayStartTest, ARestartGoesOnAtTheLoggedFrameOfItsSequence) {
  const ReplayStart s = replayStart(kStream, std::make_pair(SequenceId("07"), FrameIndex{4}));
  EXPECT_EQ(s.sequence, 1u);
  EXPECT_EQ(s.frame, 4u);
  EXPECT_TRUE(s.resend);
  // The last frame of a sequence is sent again; the replay then goes on with the next one.
  const ReplayStart end = replayStart(kStream, std::make_pair(SequenceId("00"), FrameIndex{9}));
  EXPECT_EQ(end.sequence, 0u);
  EXPECT_EQ(end.frame, 9u);
  EXPECT_TRUE(end.resend);
}

TEST(ReplayStartTest, ALoggedFrameOutsideTheStreamStartsAfresh) {
  for (const auto& last : {std::make_pair(SequenceId("04"), FrameIndex{3}), std::make_pair(SequenceId("10"), FrameIndex{5})}) {
    const ReplayStart s = replayStart(kStream, last);
    EXPECT_EQ(s.sequence, 0u) << last.first << " " << last.second;
    EXPECT_EQ(s.frame, 0u);
    EXPECT_FALSE(s.resend);
  }
}

}  // namespace
}  // namespace pls4d::scan_ingest
