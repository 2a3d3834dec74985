#include <fstream>
#include <limits>

#include <gtest/gtest.h>

#include "pls4d/core/error.hpp"
#include "pls4d/kitti/sequence.hpp"
#include "pls4d/testing/test_paths.hpp"
#include "synthetic_sequence.hpp"

namespace pls4d::kitti {
namespace {
namespace fs = std::filesystem;
using pls4d::testing::TempDir;

Error openError(const fs::path& dir) {
  try {
    Sequence::open(dir);
  } catch (const Error& e) {
    return e;
  }
  ADD_FAILURE() << "Sequence::open did not throw for " << dir;
  return Error(ErrorCode::kIo, "", "");
}

void expectContains(const std::string& text, const std::string& part) {
  EXPECT_NE(text.find(part), std::string::npos) << "'" << text << "' lacks '" << part << "'";
}

TEST(SequenceTest, OpensFramesLabelsPosesAndTimes) {
  TempDir tmp;
  const auto dir = tmp.path() / "sequences" / "05";
  const auto written = testing::writeSyntheticSequence(dir, 6, 21);
  const auto seq = Sequence::open(dir);
  EXPECT_EQ(seq.id(), "05");
  ASSERT_EQ(seq.size(), 6u);
  EXPECT_TRUE(seq.hasLabels());
  EXPECT_TRUE(seq.hasPoses());
  for (std::size_t i = 0; i < seq.size(); ++i) {
    const Frame f = seq.frame(i);
    EXPECT_EQ(f.id, (FrameId{"05", static_cast<FrameIndex>(i)}));
    EXPECT_EQ(f.cloud, written.scans[i]);
    EXPECT_EQ(f.labels, written.labels[i]);
    EXPECT_EQ(seq.labels(i), written.labels[i]);
    EXPECT_EQ(f.stamp, written.times[i]);
    EXPECT_TRUE(f.pose.isApprox(lidarPose(written.camera_poses[i], written.calib.velo_to_cam), 1e-12));
    EXPECT_TRUE(seq.pose(i).isApprox(f.pose, 0.0));
  }
  EXPECT_EQ(seq.scanPath(3), dir / "velodyne" / "000003.bin");
  EXPECT_EQ(seq.labelPath(3), dir / "labels" / "000003.label");
}

TEST(SequenceTest, LidarPosesMoveLidarPointsLikeCameraPosesMoveCameraPoints) {
  TempDir tmp;
  const auto written = testing::writeSyntheticSequence(tmp.path() / "00", 3, 22);
  const auto seq = Sequence::open(tmp.path() / "00");
  const Pose& tr = written.calib.velo_to_cam;
  const Eigen::Vector3d p_lidar(4.0, -1.0, 0.5);
  for (std::size_t i = 0; i < 3; ++i) {
    // World point in camera-0 coordinates = P_i * Tr * p; in LiDAR-0 coordinates = inv(Tr) of that.
    const Eigen::Vector3d expected = tr.inverse() * (written.camera_poses[i] * (tr * p_lidar));
    EXPECT_TRUE((seq.pose(i) * p_lidar).isApprox(expected, 1e-9));
  }
}

TEST(SequenceTest, WithoutTimesStampsAtTenHertz) {
  TempDir tmp;
  testing::writeSyntheticSequence(tmp.path() / "00", 3, 23);
  fs::remove(tmp.path() / "00" / "times.txt");
  const auto seq = Sequence::open(tmp.path() / "00");
  EXPECT_DOUBLE_EQ(seq.stamp(2), 0.2);
}

TEST(SequenceTest, WithoutLabelsAndPosesGivesEmptyLabelsAndThrowsOnPose) {
  TempDir tmp;
  testing::writeSyntheticSequence(tmp.path() / "11", 2, 24);
  fs::remove_all(tmp.path() / "11" / "labels");
  fs::remove(tmp.path() / "11" / "poses.txt");
  fs::remove(tmp.path() / "11" / "calib.txt");
  const auto seq = Sequence::open(tmp.path() / "11");
  EXPECT_FALSE(seq.hasLabels());
  EXPECT_FALSE(seq.hasPoses());
  EXPECT_TRUE(seq.frame(1).labels.empty());
  EXPECT_THROW(seq.labels(1), Error);
  EXPECT_THROW(seq.pose(1), Error);
}

TEST(SequenceTest, WithoutPosesAlignmentNeedsTheUsersConsentToIdentity) {
  TempDir tmp;
  testing::writeSyntheticSequence(tmp.path() / "11", 3, 24);
  fs::remove(tmp.path() / "11" / "poses.txt");
  const auto seq = Sequence::open(tmp.path() / "11");
  try {
    seq.posesForAlignment(false);
    FAIL() << "a sequence without poses.txt was aligned with identity poses";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kIo);
    EXPECT_EQ(e.where(), (tmp.path() / "11" / "poses.txt").string());
    expectContains(e.what(), "--identity-poses");
  }
  const auto identity = seq.posesForAlignment(true);
  ASSERT_EQ(identity.size(), 3u);
  EXPECT_TRUE(identity[2].isApprox(Pose::Identity()));
}

TEST(SequenceTest, WithPosesAlignmentUsesThem) {
  TempDir tmp;
  testing::writeSyntheticSequence(tmp.path() / "11", 3, 24);
  const auto seq = Sequence::open(tmp.path() / "11");
  const auto poses = seq.posesForAlignment(false);
  ASSERT_EQ(poses.size(), 3u);
  EXPECT_TRUE(poses[1].isApprox(seq.pose(1)));
}

TEST(SequenceTest, LabelsOfATruncatedScanBlameTheScan) {
  TempDir tmp;
  testing::writeSyntheticSequence(tmp.path() / "11", 2, 24);
  const auto seq = Sequence::open(tmp.path() / "11");
  const auto bin = seq.scanPath(1);
  fs::resize_file(bin, fs::file_size(bin) - 6);
  try {
    seq.labels(1);
    FAIL() << "labels of a truncated scan were read";
  } catch (const Error& e) {
    EXPECT_EQ(e.where(), bin.string());
    expectContains(e.what(), "truncated");
  }
}

TEST(SequenceTest, ThrowsOnFrameIndexOutOfRange) {
  TempDir tmp;
  testing::writeSyntheticSequence(tmp.path() / "00", 2, 25);
  const auto seq = Sequence::open(tmp.path() / "00");
  EXPECT_THROW(seq.scan(2), Error);
  EXPECT_THROW(seq.frame(7), Error);
}

TEST(SequenceTest, RejectsGapInFrameNumbersNamingFirstMissing) {
  TempDir tmp;
  const auto dir = tmp.path() / "00";
  testing::writeSyntheticSequence(dir, 6, 26);
  fs::remove(dir / "velodyne" / "000002.bin");
  fs::remove(dir / "velodyne" / "000004.bin");
  const Error e = openError(dir);
  EXPECT_EQ(e.code(), ErrorCode::kMismatch);
  EXPECT_EQ(e.where(), (dir / "velodyne").string());
  expectContains(e.message(), "000002.bin");
}

TEST(SequenceTest, RejectsLabelsFolderWithFramesMissing) {
  TempDir tmp;
  const auto dir = tmp.path() / "00";
  testing::writeSyntheticSequence(dir, 5, 27);
  fs::remove(dir / "labels" / "000003.label");
  const Error e = openError(dir);
  EXPECT_EQ(e.code(), ErrorCode::kMismatch);
  EXPECT_EQ(e.where(), (dir / "labels").string());
  expectContains(e.message(), "000003.label");
}

TEST(SequenceTest, RejectsLabelsBeyondTheScans) {
  TempDir tmp;
  const auto dir = tmp.path() / "00";
  testing::writeSyntheticSequence(dir, 3, 28);
  writeLabels(dir / "labels" / "000003.label", {1, 2, 3});
  expectContains(openError(dir).message(), "000003.label");
}

TEST(SequenceTest, RejectsLabelCountDifferentFromPointCount) {
  TempDir tmp;
  const auto dir = tmp.path() / "00";
  const auto written = testing::writeSyntheticSequence(dir, 3, 29);
  writeLabels(dir / "labels" / "000001.label", std::vector<std::uint32_t>(written.scans[1].size() + 1, 0));
  const auto seq = Sequence::open(dir);
  for (auto call : {+[](const Sequence& s) { s.labels(1); }, +[](const Sequence& s) { s.frame(1); }}) {
    try {
      call(seq);
      FAIL() << "expected an Error";
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::kMismatch);
      EXPECT_EQ(e.where(), (dir / "labels" / "000001.label").string());
    }
  }
}

TEST(SequenceTest, RejectsPosesShorterThanFrames) {
  TempDir tmp;
  const auto dir = tmp.path() / "00";
  const auto written = testing::writeSyntheticSequence(dir, 5, 30);
  writePoses(dir / "poses.txt", {written.camera_poses.begin(), written.camera_poses.begin() + 3});
  const Error e = openError(dir);
  EXPECT_EQ(e.code(), ErrorCode::kMismatch);
  EXPECT_EQ(e.where(), (dir / "poses.txt").string());
  expectContains(e.message(), "000003");
}

TEST(SequenceTest, RejectsMalformedPosesNamingLine) {
  TempDir tmp;
  const auto dir = tmp.path() / "00";
  testing::writeSyntheticSequence(dir, 3, 31);
  std::ofstream(dir / "poses.txt", std::ios::app) << "1 0 0 0 0 1 0 0 0 0 1 zero\n";
  const Error e = openError(dir);
  EXPECT_EQ(e.where(), (dir / "poses.txt").string() + ":4");
}

TEST(SequenceTest, RejectsTimesShorterThanFrames) {
  TempDir tmp;
  const auto dir = tmp.path() / "00";
  testing::writeSyntheticSequence(dir, 4, 32);
  writeTimes(dir / "times.txt", {0.0, 0.1});
  EXPECT_EQ(openError(dir).where(), (dir / "times.txt").string());
}

TEST(SequenceTest, RejectsPosesWithoutCalibAndCalibWithoutTr) {
  TempDir tmp;
  const auto dir = tmp.path() / "00";
  testing::writeSyntheticSequence(dir, 2, 33);
  fs::remove(dir / "calib.txt");
  EXPECT_EQ(openError(dir).where(), (dir / "calib.txt").string());
  std::ofstream(dir / "calib.txt") << "P0: 1 0 0 0 0 1 0 0 0 0 1 0\n";
  const Error e = openError(dir);
  EXPECT_EQ(e.where(), (dir / "calib.txt").string());
  expectContains(e.message(), "Tr");
}

TEST(SequenceTest, RejectsMissingOrEmptyVelodyneFolderAndMissingSequence) {
  TempDir tmp;
  EXPECT_EQ(openError(tmp.path() / "nope").code(), ErrorCode::kIo);
  fs::create_directories(tmp.path() / "00");
  EXPECT_EQ(openError(tmp.path() / "00").where(), (tmp.path() / "00" / "velodyne").string());
  fs::create_directories(tmp.path() / "00" / "velodyne");
  EXPECT_EQ(openError(tmp.path() / "00").where(), (tmp.path() / "00" / "velodyne").string());
}

TEST(SequenceTest, RejectsScanFileNotNamedAsFrame) {
  TempDir tmp;
  const auto dir = tmp.path() / "00";
  testing::writeSyntheticSequence(dir, 2, 34);
  std::ofstream(dir / "velodyne" / "12.bin") << "0123456789abcdef";
  EXPECT_EQ(openError(dir).where(), (dir / "velodyne" / "12.bin").string());
}

TEST(SequenceTest, ReportsEmptyScanWhenRead) {
  TempDir tmp;
  const auto dir = tmp.path() / "00";
  testing::writeSyntheticSequence(dir, 2, 35);
  std::ofstream(dir / "velodyne" / "000001.bin", std::ios::trunc).flush();
  const auto seq = Sequence::open(dir);  // lazy: scans are not read at open
  try {
    seq.scan(1);
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_EQ(e.where(), (dir / "velodyne" / "000001.bin").string());
  }
}

TEST(SequenceTest, AppliesScanOptionsToEveryScan) {
  TempDir tmp;
  const auto dir = tmp.path() / "00";
  auto written = testing::writeSyntheticSequence(dir, 2, 36);
  written.scans[1].xyz(5).z() = std::numeric_limits<float>::quiet_NaN();
  writeScan(dir / "velodyne" / "000001.bin", written.scans[1]);
  EXPECT_THROW(Sequence::open(dir).scan(1), Error);
  std::vector<std::uint32_t> zeroed;
  const auto seq = Sequence::open(dir, ScanReadOptions{NonFinitePolicy::kZero, &zeroed});
  EXPECT_EQ(seq.frame(1).labels.size(), written.scans[1].size());
  EXPECT_EQ(zeroed, std::vector<std::uint32_t>{5});
}

}  // namespace
}  // namespace pls4d::kitti
