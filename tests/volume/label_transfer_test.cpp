#include "pls4d/volume/label_transfer.hpp"

#include <random>

#include <gtest/gtest.h>

#include "pls4d/core/error.hpp"

namespace pls4d::volume {
namespace {

TEST(LabelTransferTest, EachQueryTakesTheLabelOfTheNearestSourcePoint) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> u(-10.0f, 10.0f);
  std::vector<float> src(3 * 2000), qry(3 * 500);
  for (auto& x : src) x = u(rng);
  for (auto& x : qry) x = u(rng);
  std::vector<std::uint32_t> labels(2000);
  for (std::size_t i = 0; i < labels.size(); ++i) labels[i] = static_cast<std::uint32_t>(rng() % 20);
  const auto got = transferLabelsNearest(src.data(), 2000, 3, labels, qry.data(), 500, 3);
  ASSERT_EQ(got.size(), 500u);
  for (std::size_t q = 0; q < 500; ++q) {
    // Brute force.
    std::size_t best = 0;
    float bd = 1e30f;
    for (std::size_t s = 0; s < 2000; ++s) {
      float d = 0;
      for (int a = 0; a < 3; ++a) d += (src[3 * s + a] - qry[3 * q + a]) * (src[3 * s + a] - qry[3 * q + a]);
      if (d < bd) {
        bd = d;
        best = s;
      }
    }
    EXPECT_EQ(got[q], labels[best]) << "query " << q;
  }
}

TEST(LabelTransferTest, ReadsStridedArrays) {
  // Source in x, y, z, r layout; queries 3 wide.
  const std::vector<float> src = {0, 0, 0, 9, 10, 0, 0, 9};
  const std::vector<float> qry = {1, 0, 0, 8, 0, 0};
  const auto idx = nearestSourceIndices(src.data(), 2, 4, qry.data(), 2, 3);
  EXPECT_EQ(idx, (std::vector<std::uint32_t>{0, 1}));
}

TEST(LabelTransferTest, RejectsMissingSourceAndMismatchedLabels) {
  const std::vector<float> q = {0, 0, 0};
  EXPECT_THROW(nearestSourceIndices(nullptr, 0, 3, q.data(), 1, 3), Error);
  EXPECT_TRUE(nearestSourceIndices(nullptr, 0, 3, q.data(), 0, 3).empty());
  const std::vector<float> s = {0, 0, 0, 1, 1, 1};
  try {
    transferLabelsNearest(s.data(), 2, 3, {1}, q.data(), 1, 3);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kMismatch);
  }
}

}  // namespace
}  // namespace pls4d::volume
