#include <fstream>
#include <random>

#include <gtest/gtest.h>

#include "pls4d/core/error.hpp"
#include "pls4d/kitti/files.hpp"
#include "pls4d/testing/test_paths.hpp"

namespace pls4d::kitti {
namespace {

TEST(TimesFileTest, ReadsOneTimestampPerLine) {
  testing::TempDir dir;
  std::ofstream(dir.path() / "times.txt") << "0.000000e+00\n1.037359e-01\n2.073381e-01\n";
  EXPECT_EQ(readTimes(dir.path() / "times.txt"), (std::vector<double>{0.0, 1.037359e-01, 2.073381e-01}));
}

TEST(TimesFileTest, RoundTripsBitExact) {
  testing::TempDir dir;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> t(0.0, 500.0);
  std::vector<double> times(300);
  for (auto& x : times) x = t(rng);
  writeTimes(dir.path() / "times.txt", times);
  EXPECT_EQ(readTimes(dir.path() / "times.txt"), times);
}

TEST(TimesFileTest, RejectsMalformedLineNamingIt) {
  testing::TempDir dir;
  const auto file = dir.path() / "times.txt";
  std::ofstream(file) << "0.0\n0.1 0.2\n";
  try {
    readTimes(file);
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kFormat);
    EXPECT_EQ(e.where(), file.string() + ":2");
  }
  std::ofstream(file) << "0.0\nabc\n";
  EXPECT_THROW(readTimes(file), Error);
}

}  // namespace
}  // namespace pls4d::kitti
