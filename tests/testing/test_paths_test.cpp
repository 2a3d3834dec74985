// The real-data policy: tests run on the data, a user's clone skips them, CI fails without them.
#include <gtest/gtest.h>

#include "pls4d/testing/test_paths.hpp"

namespace pls4d::testing {
namespace {

TEST(RealDataActionTest, RunsWheneverTheDataIsThere) {
  EXPECT_EQ(realDataAction(true, nullptr), RealDataAction::kRun);
  EXPECT_EQ(realDataAction(true, "true"), RealDataAction::kRun);
}

TEST(RealDataActionTest, AUsersCloneSkips) {
  EXPECT_EQ(realDataAction(false, nullptr), RealDataAction::kSkip);
  EXPECT_EQ(realDataAction(false, ""), RealDataAction::kSkip);
  EXPECT_EQ(realDataAction(false, "false"), RealDataAction::kSkip);
}

TEST(RealDataActionTest, CiFailsWithoutTheData) { EXPECT_EQ(realDataAction(false, "true"), RealDataAction::kFail); }

}  // namespace
}  // namespace pls4d::testing
