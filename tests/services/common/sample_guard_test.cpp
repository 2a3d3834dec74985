#include "pls4d/service/sample_guard.hpp"

#include <stdexcept>

#include <gtest/gtest.h>

#include "pls4d/core/error.hpp"

namespace pls4d::service {

TEST(SampleGuardTest, BadSampleIsDroppedAndTheNextOneIsProcessed) {
  SampleGuard guard("tracker");
  int processed = 0;
  EXPECT_FALSE(guard.run("pls4d/network_output", "08", 3, [] {
    throw Error(ErrorCode::kMismatch, "pls4d/network_output", "embedding of 5 values for 2 points");
  }));
  EXPECT_TRUE(guard.run("pls4d/network_output", "08", 4, [&] { ++processed; }));
  EXPECT_EQ(processed, 1);
  EXPECT_EQ(guard.dropped(), 1u);
}

TEST(SampleGuardTest, ABugIsNotSwallowed) {
  SampleGuard guard("tracker");
  EXPECT_THROW(guard.run("t", "08", 0, [] { throw std::logic_error("bug"); }), std::logic_error);
  EXPECT_EQ(guard.dropped(), 0u);
}

TEST(SampleGuardTest, SequenceIsCopiedBeforeTheWorkMovesTheHeader) {
  SampleGuard guard("ego_align");
  std::string sequence = "04";
  guard.run("pls4d/raw_scan", sequence, 1, [&] {
    std::string moved = std::move(sequence);
    throw Error(ErrorCode::kFormat, "pose", "not rigid");
  });
  EXPECT_EQ(guard.dropped(), 1u);
}

}  // namespace pls4d::service
