// The sampler service's wait for feedback, driven by hand-made time points (no sleeping).
#include <chrono>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "pls4d/pipeline/feedback_wait.hpp"
#include "pls4d/pipeline/head_of_line_queue.hpp"

namespace pls4d::pipeline {
namespace {

using std::chrono::milliseconds;

TEST(FeedbackWaitTest, TheFirstFrameOfASequenceNeverWaits) {
  const FeedbackWait wait(4, milliseconds(500));
  EXPECT_EQ(wait.missing("00", 0), 0u);
  EXPECT_FALSE(wait.holds("00", 0, milliseconds(0)));
}

TEST(FeedbackWaitTest, AFrameWaitsForThePastScansOfItsWindowOnly) {
  FeedbackWait wait(4, milliseconds(500));
  for (FrameIndex f = 0; f < 5; ++f) wait.volumeSent("00", f);
  // Frame 5's window is 2, 3, 4 (frame 1 is outside it; frame 0, which no later window
  // reaches, is forgotten).
  EXPECT_EQ(wait.missing("00", 5), 3u);
  wait.predictionArrived("00", 0);  // forgotten already: changes nothing
  EXPECT_EQ(wait.missing("00", 5), 3u);
  wait.predictionArrived("00", 3);
  EXPECT_EQ(wait.missing("00", 5), 2u);
  wait.predictionArrived("00", 2);
  wait.predictionArrived("00", 4);
  EXPECT_EQ(wait.missing("00", 5), 0u);
  EXPECT_FALSE(wait.holds("00", 5, milliseconds(0)));
}

TEST(FeedbackWaitTest, HoldsUntilTheTimeoutThenLetsTheFrameThrough) {
  FeedbackWait wait(4, milliseconds(500));
  wait.volumeSent("00", 0);
  EXPECT_TRUE(wait.holds("00", 1, milliseconds(0)));
  EXPECT_TRUE(wait.holds("00", 1, milliseconds(499)));
  EXPECT_FALSE(wait.holds("00", 1, milliseconds(500)));
  EXPECT_EQ(wait.missing("00", 1), 1u);  // still missing: the volume samples it by stand-ins
}

TEST(FeedbackWaitTest, ANewSequenceForgetsTheOldOnesPredictions) {
  FeedbackWait wait(4, milliseconds(500));
  wait.volumeSent("00", 7);
  EXPECT_EQ(wait.missing("01", 8), 0u);  // another sequence: nothing of it is awaited
  wait.volumeSent("01", 0);
  EXPECT_EQ(wait.missing("00", 8), 0u);
  EXPECT_EQ(wait.missing("01", 1), 1u);
  wait.predictionArrived("00", 0);  // the old sequence's frame 0 is not the new one's
  EXPECT_EQ(wait.missing("01", 1), 1u);
}

TEST(FeedbackWaitTest, TauOneNeverWaits) {
  FeedbackWait wait(1, milliseconds(500));
  wait.volumeSent("00", 0);
  EXPECT_EQ(wait.missing("00", 1), 0u);
}

// While no prediction arrives at all (the stages after the sampler are down and restarting),
// the longer stall timeout applies; predictions that keep coming, only late, keep the short one.
TEST(FeedbackWaitTest, AStalledChainIsWaitedForLongerThanASlowOne) {
  using Clock = FeedbackWait::Clock;
  const Clock::time_point t0{};
  FeedbackWait wait(4, milliseconds(500), milliseconds(8000));
  wait.volumeSent("00", 0);
  wait.predictionArrived("00", 0, t0);
  wait.volumeSent("00", 1);
  // Frame 2 needs frame 1's predictions. Slow: the last prediction is recent.
  EXPECT_TRUE(wait.holds("00", 2, milliseconds(400), t0 + milliseconds(400)));
  EXPECT_FALSE(wait.stalled(t0 + milliseconds(400)));
  EXPECT_FALSE(wait.holds("00", 2, milliseconds(600), t0 + milliseconds(450)));
  // Stalled: nothing arrived for longer than the timeout.
  EXPECT_TRUE(wait.stalled(t0 + milliseconds(600)));
  EXPECT_TRUE(wait.holds("00", 2, milliseconds(600), t0 + milliseconds(600)));
  EXPECT_TRUE(wait.holds("00", 2, milliseconds(7900), t0 + milliseconds(7900)));
  EXPECT_FALSE(wait.holds("00", 2, milliseconds(8000), t0 + milliseconds(8000)));
  wait.predictionArrived("00", 1, t0 + milliseconds(5000));
  EXPECT_FALSE(wait.holds("00", 2, milliseconds(0), t0 + milliseconds(5000)));  // nothing missing
  // Without a stall timeout the old rule stays.
  FeedbackWait plain(4, milliseconds(500));
  plain.volumeSent("00", 0);
  plain.predictionArrived("00", 0, t0);
  plain.volumeSent("00", 1);
  EXPECT_FALSE(plain.holds("00", 2, milliseconds(600), t0 + milliseconds(5000)));
}

TEST(FeedbackWaitTest, PredictionsThatCameBeforeTheirVolumeWasCountedAreNotAwaited) {
  // A restarted sampler takes the tracker's resent feedback of frame 16 (a skipped scan: no
  // predictions to keep) before its scan, which it then counts as sent before the restart.
  FeedbackWait wait(4, milliseconds(500));
  wait.volumeSent("00", 15);
  wait.predictionArrived("00", 15);
  wait.predictionArrived("00", 16);
  wait.volumeSent("00", 16);
  EXPECT_EQ(wait.missing("00", 17), 0u) << "frame 17 would wait for feedback that already came";
  wait.volumeSent("00", 17);
  EXPECT_EQ(wait.missing("00", 18), 1u);  // 17's own is still to come
  // Early feedback of frame 18 of another sequence does not count for this one's frame 18.
  wait.predictionArrived("01", 18);
  wait.volumeSent("00", 18);
  EXPECT_EQ(wait.missing("00", 19), 2u);
}

TEST(HeadOfLineQueueTest, AnItemsWaitStartsWhenItReachesTheHead) {
  using Clock = HeadOfLineQueue<int>::Clock;
  const Clock::time_point t0{};
  HeadOfLineQueue<int> q;
  q.push(1, t0);
  q.push(2, t0 + milliseconds(10));
  EXPECT_EQ(q.front(), 1);
  EXPECT_EQ(q.waited(t0 + milliseconds(700)), milliseconds(700));
  q.pop(t0 + milliseconds(700));  // item 2 queued 690 ms behind item 1: its wait starts now
  EXPECT_EQ(q.front(), 2);
  EXPECT_EQ(q.waited(t0 + milliseconds(700)), milliseconds(0));
  EXPECT_EQ(q.waited(t0 + milliseconds(750)), milliseconds(50));
}

TEST(HeadOfLineQueueTest, AnItemThatArrivesAfterThePopKeepsItsArrival) {
  using Clock = HeadOfLineQueue<int>::Clock;
  const Clock::time_point t0{};
  HeadOfLineQueue<int> q;
  q.push(1, t0);
  q.push(2, t0 + milliseconds(300));
  q.pop(t0 + milliseconds(100));
  EXPECT_EQ(q.waited(t0 + milliseconds(400)), milliseconds(100));
  q.pop(t0 + milliseconds(400));
  EXPECT_TRUE(q.empty());
}

TEST(HeadOfLineQueueTest, AnInsertedItemGoesBeforeTheFirstItCountsAsBefore) {
  using Clock = HeadOfLineQueue<int>::Clock;
  const Clock::time_point t0{};
  const auto less = [](int a, int b) { return a < b; };
  HeadOfLineQueue<int> q;
  q.insert(18, t0, less);
  q.insert(20, t0 + milliseconds(5), less);
  q.insert(16, t0 + milliseconds(10), less);  // to the head: its wait starts at its arrival
  q.insert(17, t0 + milliseconds(20), less);
  q.insert(19, t0 + milliseconds(30), less);
  std::vector<int> order;
  EXPECT_EQ(q.front(), 16);
  EXPECT_EQ(q.waited(t0 + milliseconds(50)), milliseconds(40));
  while (!q.empty()) {
    order.push_back(q.front());
    q.pop(t0 + milliseconds(50));
  }
  EXPECT_EQ(order, (std::vector<int>{16, 17, 18, 19, 20}));
  // 18 was the head before 16 came: as the head again, it waits from then on, not from its arrival.
  HeadOfLineQueue<int> r;
  r.insert(18, t0, less);
  r.insert(16, t0 + milliseconds(400), less);
  r.pop(t0 + milliseconds(450));
  EXPECT_EQ(r.front(), 18);
  EXPECT_EQ(r.waited(t0 + milliseconds(500)), milliseconds(50));
}

}  // namespace
}  // namespace pls4d::pipeline
