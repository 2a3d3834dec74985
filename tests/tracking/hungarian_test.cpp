#include "pls4d/tracking/hungarian.hpp"

#include <algorithm>
#include <numeric>
#include <random>
#include <set>

#include <gtest/gtest.h>

namespace pls4d::tracking {
namespace {

// Exhaustive minimum over all injective maps of the smaller side into the larger.
double bruteForce(const Eigen::MatrixXd& c) {
  const bool wide = c.rows() <= c.cols();
  const Eigen::MatrixXd a = wide ? c : Eigen::MatrixXd(c.transpose());
  std::vector<int> cols(static_cast<std::size_t>(a.cols()));
  std::iota(cols.begin(), cols.end(), 0);
  double best = 1e300;
  do {
    double s = 0.0;
    for (Eigen::Index r = 0; r < a.rows(); ++r) s += a(r, cols[static_cast<std::size_t>(r)]);
    best = std::min(best, s);
  } while (std::next_permutation(cols.begin(), cols.end()));
  return best;
}

}  // namespace

TEST(HungarianTest, MatchesBruteForceOnRandomSmallMatrices) {
  std::mt19937 rng(42);
  std::uniform_int_distribution<int> size(1, 6);
  std::uniform_real_distribution<double> value(-5.0, 5.0);
  for (int trial = 0; trial < 300; ++trial) {
    const int rows = size(rng), cols = size(rng);
    Eigen::MatrixXd c(rows, cols);
    for (int r = 0; r < rows; ++r)
      for (int k = 0; k < cols; ++k) c(r, k) = trial % 3 == 0 ? std::round(value(rng)) : value(rng);  // ties too
    const auto match = solveAssignment(c);
    ASSERT_EQ(match.size(), static_cast<std::size_t>(rows));
    std::set<int> used;
    double total = 0.0;
    int assigned = 0;
    for (int r = 0; r < rows; ++r) {
      if (match[static_cast<std::size_t>(r)] < 0) continue;
      ASSERT_LT(match[static_cast<std::size_t>(r)], cols);
      ASSERT_TRUE(used.insert(match[static_cast<std::size_t>(r)]).second) << "column used twice";
      total += c(r, match[static_cast<std::size_t>(r)]);
      ++assigned;
    }
    EXPECT_EQ(assigned, std::min(rows, cols));
    EXPECT_NEAR(total, bruteForce(c), 1e-9) << "trial " << trial << "\n" << c;
  }
}

TEST(HungarianTest, EmptyMatrixGivesNoAssignment) {
  EXPECT_EQ(solveAssignment(Eigen::MatrixXd(3, 0)), (std::vector<int>{-1, -1, -1}));
  EXPECT_TRUE(solveAssignment(Eigen::MatrixXd(0, 2)).empty());
}

}  // namespace pls4d::tracking
