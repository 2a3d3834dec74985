#include <cstring>
#include <fstream>
#include <random>

#include <gtest/gtest.h>

#include "pls4d/core/error.hpp"
#include "pls4d/kitti/files.hpp"
#include "pls4d/testing/test_paths.hpp"

namespace pls4d::kitti {
namespace {

std::vector<Pose> randomPoses(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> angle(-3.14, 3.14), shift(-500.0, 500.0);
  std::vector<Pose> poses;
  for (std::size_t i = 0; i < n; ++i) {
    Pose p = Pose::Identity();
    p.rotate(Eigen::AngleAxisd(angle(rng), Eigen::Vector3d(shift(rng), shift(rng), shift(rng)).normalized()));
    p.translation() = Eigen::Vector3d(shift(rng), shift(rng), shift(rng));
    poses.push_back(p);
  }
  return poses;
}

void writeText(const std::filesystem::path& file, const std::string& text) { std::ofstream(file) << text; }

bool bitEqual(const Pose& a, const Pose& b) {
  return std::memcmp(a.matrix().data(), b.matrix().data(), sizeof(double) * 16) == 0;
}

const char* kTwoPoses =
    "1 9.31323e-10 -3.27418e-11 0 -9.31323e-10 1 -4.65661e-10 7.45058e-09 1.09139e-11 -9.31323e-10 1 0\n"
    "0.999991 -0.00316351 -0.00274942 -0.00135393 0.00316045 0.999994 -0.00111659 -0.0248245 0.00275294 "
    "0.00110789 0.999996 0.672716\n";

TEST(PosesFileTest, ReadsRowMajor3x4PerLine) {
  testing::TempDir dir;
  writeText(dir.path() / "poses.txt", kTwoPoses);
  const auto poses = readPoses(dir.path() / "poses.txt");
  ASSERT_EQ(poses.size(), 2u);
  EXPECT_EQ(poses[1].translation(), Eigen::Vector3d(-0.00135393, -0.0248245, 0.672716));
  EXPECT_EQ(poses[1].matrix()(0, 1), -0.00316351);
  EXPECT_EQ(poses[1].matrix().row(3), Eigen::RowVector4d(0, 0, 0, 1));
}

TEST(PosesFileTest, RoundTripsBitExact) {
  testing::TempDir dir;
  const auto poses = randomPoses(50, 11);
  writePoses(dir.path() / "poses.txt", poses);
  const auto back = readPoses(dir.path() / "poses.txt");
  ASSERT_EQ(back.size(), poses.size());
  for (std::size_t i = 0; i < poses.size(); ++i) EXPECT_TRUE(bitEqual(back[i], poses[i])) << i;
}

TEST(PosesFileTest, RoundTripsSemanticKittiTextBitExact) {
  testing::TempDir dir;
  writeText(dir.path() / "a.txt", kTwoPoses);
  const auto poses = readPoses(dir.path() / "a.txt");
  writePoses(dir.path() / "b.txt", poses);
  const auto back = readPoses(dir.path() / "b.txt");
  ASSERT_EQ(back.size(), poses.size());
  for (std::size_t i = 0; i < poses.size(); ++i) EXPECT_TRUE(bitEqual(back[i], poses[i])) << i;
}

TEST(PosesFileTest, AcceptsCrLfAndTrailingBlankLines) {
  testing::TempDir dir;
  writeText(dir.path() / "poses.txt", "1 0 0 1 0 1 0 2 0 0 1 3\r\n1 0 0 4 0 1 0 5 0 0 1 6\r\n\n  \n");
  const auto poses = readPoses(dir.path() / "poses.txt");
  ASSERT_EQ(poses.size(), 2u);
  EXPECT_EQ(poses[1].translation(), Eigen::Vector3d(4, 5, 6));
}

TEST(PosesFileTest, RejectsMalformedNumberNamingLine) {
  testing::TempDir dir;
  const auto file = dir.path() / "poses.txt";
  writeText(file, "1 0 0 1 0 1 0 2 0 0 1 3\n1 0 0 4 0 1 0 5x 0 0 1 6\n");
  try {
    readPoses(file);
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kFormat);
    EXPECT_EQ(e.where(), file.string() + ":2");
    EXPECT_NE(e.message().find("'5x'"), std::string::npos) << e.what();
  }
}

TEST(PosesFileTest, RejectsWrongCountNamingLine) {
  testing::TempDir dir;
  const auto file = dir.path() / "poses.txt";
  writeText(file, "1 0 0 1 0 1 0 2 0 0 1 3\n1 0 0 1 0 1 0 2 0 0 1 3\n1 0 0 4 0 1 0 5 0 0 1\n");
  try {
    readPoses(file);
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_EQ(e.where(), file.string() + ":3");
    EXPECT_NE(e.message().find("found 11"), std::string::npos) << e.what();
  }
}

TEST(PosesFileTest, RejectsNonFiniteNumbers) {
  testing::TempDir dir;
  writeText(dir.path() / "poses.txt", "1 0 0 nan 0 1 0 2 0 0 1 3\n");
  EXPECT_THROW(readPoses(dir.path() / "poses.txt"), Error);
  writeText(dir.path() / "poses.txt", "1 0 0 1e999 0 1 0 2 0 0 1 3\n");
  EXPECT_THROW(readPoses(dir.path() / "poses.txt"), Error);
}

TEST(PosesFileTest, RejectsEmptyFile) {
  testing::TempDir dir;
  writeText(dir.path() / "poses.txt", "");
  try {
    readPoses(dir.path() / "poses.txt");
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kFormat);
    EXPECT_EQ(e.where(), (dir.path() / "poses.txt").string());
  }
}

TEST(LidarPoseTest, CameraPoseInvertsLidarPose) {
  const auto poses = randomPoses(3, 12);
  const Pose lidar = lidarPose(poses[0], poses[1]);
  EXPECT_TRUE(cameraPose(lidar, poses[1]).isApprox(poses[0], 1e-12));
  // inv(Tr) * P * Tr maps a LiDAR point the same way as P applied in camera coordinates.
  const Eigen::Vector3d x(1.5, -2.0, 0.3);
  EXPECT_TRUE((poses[1] * (lidar * x)).isApprox(poses[0] * (poses[1] * x), 1e-9));
}

}  // namespace
}  // namespace pls4d::kitti
