#include <cmath>
#include <cstring>
#include <functional>
#include <fstream>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "pls4d/core/error.hpp"
#include "pls4d/kitti/files.hpp"
#include "pls4d/testing/test_paths.hpp"

namespace pls4d::kitti {
namespace {

PointCloud randomCloud(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> coord(-80.0f, 80.0f);
  std::uniform_real_distribution<float> rem(0.0f, 1.0f);
  PointCloud cloud;
  for (std::size_t i = 0; i < n; ++i) cloud.push_back(coord(rng), coord(rng), coord(rng), rem(rng));
  return cloud;
}

void writeRawBytes(const std::filesystem::path& file, std::size_t bytes) {
  std::ofstream out(file, std::ios::binary);
  const std::string data(bytes, '\x01');
  out.write(data.data(), static_cast<std::streamsize>(data.size()));
}

ErrorCode codeOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.code();
  }
  ADD_FAILURE() << "no pls4d::Error thrown";
  return ErrorCode::kInvalidArgument;
}

TEST(ScanFileTest, RoundTripsBitExact) {
  testing::TempDir dir;
  const auto cloud = randomCloud(1000, 1);
  writeScan(dir.path() / "000000.bin", cloud);
  EXPECT_EQ(std::filesystem::file_size(dir.path() / "000000.bin"), 1000u * 16u);
  const auto back = readScan(dir.path() / "000000.bin");
  ASSERT_EQ(back.size(), cloud.size());
  EXPECT_EQ(std::memcmp(back.data(), cloud.data(), cloud.size() * 16), 0);
}

TEST(ScanFileTest, WriterCreatesMissingFolders) {
  testing::TempDir dir;
  const auto file = dir.path() / "a" / "b" / "velodyne" / "000003.bin";
  writeScan(file, randomCloud(5, 2));
  EXPECT_EQ(readScan(file).size(), 5u);
}

TEST(ScanFileTest, RejectsSizeNotMultipleOf16NamingTheFile) {
  testing::TempDir dir;
  const auto file = dir.path() / "000000.bin";
  writeRawBytes(file, 16 * 10 + 4);
  try {
    readScan(file);
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kFormat);
    EXPECT_EQ(e.where(), file.string());
    EXPECT_NE(e.message().find("multiple of 16"), std::string::npos) << e.what();
  }
}

TEST(ScanFileTest, RejectsEmptyFile) {
  testing::TempDir dir;
  const auto file = dir.path() / "000000.bin";
  writeRawBytes(file, 0);
  try {
    readScan(file);
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kFormat);
    EXPECT_EQ(e.where(), file.string());
    EXPECT_NE(e.message().find("empty"), std::string::npos) << e.what();
  }
}

TEST(ScanFileTest, RejectsMissingFileAndFolderAsIoError) {
  testing::TempDir dir;
  EXPECT_EQ(codeOf([&] { readScan(dir.path() / "missing.bin"); }), ErrorCode::kIo);
  std::filesystem::create_directories(dir.path() / "folder.bin");
  EXPECT_EQ(codeOf([&] { readScan(dir.path() / "folder.bin"); }), ErrorCode::kIo);
}

TEST(ScanFileTest, RefusesToWriteEmptyCloud) {
  testing::TempDir dir;
  EXPECT_EQ(codeOf([&] { writeScan(dir.path() / "x.bin", PointCloud()); }), ErrorCode::kInvalidArgument);
}

class NonFiniteScanTest : public ::testing::TestWithParam<float> {};

TEST_P(NonFiniteScanTest, RejectsByDefaultNamingFirstBadPoint) {
  testing::TempDir dir;
  auto cloud = randomCloud(200, 3);
  cloud.xyz(137).y() = GetParam();
  cloud.remission(150) = GetParam();
  const auto file = dir.path() / "000000.bin";
  writeScan(file, cloud);
  try {
    readScan(file);
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kFormat);
    EXPECT_EQ(e.where(), file.string());
    EXPECT_NE(e.message().find("point 137 "), std::string::npos) << e.what();
  }
}

TEST_P(NonFiniteScanTest, ZeroPolicyKeepsAlignmentAndReportsIndices) {
  testing::TempDir dir;
  auto cloud = randomCloud(200, 4);
  cloud.xyz(10).x() = GetParam();
  cloud.remission(199) = GetParam();
  const auto file = dir.path() / "000000.bin";
  writeScan(file, cloud);
  std::vector<std::uint32_t> zeroed{42};  // stale content must be replaced
  ScanReadOptions options;
  options.non_finite = NonFinitePolicy::kZero;
  options.zeroed_points = &zeroed;
  const auto back = readScan(file, options);
  ASSERT_EQ(back.size(), cloud.size());
  EXPECT_EQ(zeroed, (std::vector<std::uint32_t>{10, 199}));
  for (std::size_t i : {std::size_t{10}, std::size_t{199}}) {
    EXPECT_EQ(back.xyz(i), Eigen::Vector3f::Zero());
    EXPECT_EQ(back.remission(i), 0.0f);
  }
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (i == 10 || i == 199) continue;
    ASSERT_EQ(back.xyz(i), cloud.xyz(i)) << i;
  }
}

INSTANTIATE_TEST_SUITE_P(NanAndInf, NonFiniteScanTest,
                         ::testing::Values(std::numeric_limits<float>::quiet_NaN(),
                                           std::numeric_limits<float>::infinity(),
                                           -std::numeric_limits<float>::infinity()));

TEST(ScanFileTest, ZeroPolicyLeavesFiniteScanUntouched) {
  testing::TempDir dir;
  const auto cloud = randomCloud(64, 5);
  writeScan(dir.path() / "s.bin", cloud);
  std::vector<std::uint32_t> zeroed{1, 2};
  ScanReadOptions options{NonFinitePolicy::kZero, &zeroed};
  EXPECT_EQ(readScan(dir.path() / "s.bin", options), cloud);
  EXPECT_TRUE(zeroed.empty());
}

TEST(FrameNameTest, PadsToSixDigits) {
  EXPECT_EQ(frameName(0), "000000");
  EXPECT_EQ(frameName(4541), "004541");
}

}  // namespace
}  // namespace pls4d::kitti
