#include "frame_set.hpp"

#include <gtest/gtest.h>

#include <random>
#include <set>

namespace pls4d::metrics_sink {
namespace {

TEST(FrameSetTest, InOrderFramesAreOneRun) {
  FrameSet s;
  for (FrameIndex f = 0; f < 100000; ++f) EXPECT_TRUE(s.insert(f));
  EXPECT_EQ(s.runs(), 1u);  // memory does not grow with the frames
  EXPECT_FALSE(s.insert(500));
  EXPECT_EQ(s.last(), 99999u);
}

TEST(FrameSetTest, GapsAndLateFramesJoinTheirNeighbours) {
  FrameSet s;
  EXPECT_FALSE(s.last().has_value());
  EXPECT_FALSE(s.before(3).has_value());
  for (FrameIndex f : {0u, 1u, 4u, 5u, 9u}) s.insert(f);
  EXPECT_EQ(s.runs(), 3u);
  EXPECT_EQ(s.before(4), 1u);
  EXPECT_EQ(s.before(5), 4u);
  EXPECT_EQ(s.before(9), 5u);
  EXPECT_FALSE(s.before(0).has_value());
  EXPECT_FALSE(s.contains(3));
  s.insert(3);
  s.insert(2);  // closes the gap between [0, 1] and [3, 5]
  EXPECT_EQ(s.runs(), 2u);
  EXPECT_TRUE(s.contains(2));
  EXPECT_FALSE(s.contains(6));
}

// The same answers as the std::set it replaced, for frames in any order.
TEST(FrameSetTest, AgreesWithAnOrderedSet) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<FrameIndex> frame(0, 300);
  FrameSet s;
  std::set<FrameIndex> reference;
  for (int i = 0; i < 2000; ++i) {
    const FrameIndex f = frame(rng);
    ASSERT_EQ(s.insert(f), reference.insert(f).second) << f;
    const FrameIndex q = frame(rng);
    ASSERT_EQ(s.contains(q), reference.count(q) == 1) << q;
    const auto it = reference.lower_bound(q);
    const std::optional<FrameIndex> before = it == reference.begin() ? std::nullopt : std::optional(*std::prev(it));
    ASSERT_EQ(s.before(q), before) << q;
    ASSERT_EQ(s.last(), *reference.rbegin());
  }
}

}  // namespace
}  // namespace pls4d::metrics_sink
