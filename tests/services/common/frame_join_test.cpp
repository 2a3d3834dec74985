#include "pls4d/service/frame_join.hpp"

#include <gtest/gtest.h>

#include <string>

namespace pls4d::service {
namespace {

using Join = FrameJoin<std::string, int>;

TEST(FrameJoinTest, PairsAFrameWhicheverSideComesFirst) {
  Join join(4);
  EXPECT_FALSE(join.addFirst({"00", 1}, "scan1"));
  EXPECT_FALSE(join.addSecond({"00", 2}, 20));
  const auto a = join.addSecond({"00", 1}, 10);
  ASSERT_TRUE(a);
  EXPECT_EQ(a->first, "scan1");
  EXPECT_EQ(a->second, 10);
  const auto b = join.addFirst({"00", 2}, "scan2");
  ASSERT_TRUE(b);
  EXPECT_EQ(b->first, "scan2");
  EXPECT_EQ(b->second, 20);
  EXPECT_EQ(join.pending(), 0u);
  EXPECT_TRUE(join.takeDropped().empty());
}

TEST(FrameJoinTest, SequencesAreKeptApart) {
  Join join(4);
  EXPECT_FALSE(join.addFirst({"00", 3}, "a"));
  EXPECT_FALSE(join.addSecond({"01", 3}, 1));
  EXPECT_EQ(join.pending(), 2u);
}

TEST(FrameJoinTest, AFrameWhoseOtherHalfNeverComesIsDroppedAndReportedBeyondCapacity) {
  Join join(2);
  EXPECT_FALSE(join.addFirst({"00", 0}, "lost"));  // its labels never come
  EXPECT_FALSE(join.addFirst({"00", 1}, "s1"));
  EXPECT_FALSE(join.addFirst({"00", 2}, "s2"));
  const auto dropped = join.takeDropped();
  ASSERT_EQ(dropped.size(), 1u);
  EXPECT_EQ(dropped[0].second, 0u);
  EXPECT_TRUE(join.takeDropped().empty());
  EXPECT_TRUE(join.addSecond({"00", 1}, 1));
  EXPECT_TRUE(join.addSecond({"00", 2}, 2));
  EXPECT_FALSE(join.addSecond({"00", 0}, 0));  // too late: held, not paired with a dropped scan
}

}  // namespace
}  // namespace pls4d::service
