#include "pls4d/alignment/pose_check.hpp"

#include <cmath>
#include <fstream>
#include <limits>

#include <gtest/gtest.h>

#include "pls4d/alignment/alignment_options.hpp"
#include "pls4d/alignment/pose_table.hpp"
#include "pls4d/core/error.hpp"
#include "pls4d/core/paths.hpp"
#include "pls4d/testing/test_paths.hpp"

namespace pls4d::alignment {
namespace {

Pose rotated(double yaw, const Eigen::Vector3d& t) {
  Pose p = Pose::Identity();
  p.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  p.translation() = t;
  return p;
}

ErrorCode codeOf(const Pose& p) {
  try {
    checkRigidPose(p, "test pose", 1e-4);
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("test pose"), std::string::npos) << e.what();
    return e.code();
  }
  ADD_FAILURE() << "no error";
  return ErrorCode::kIo;
}

TEST(PoseCheckTest, AcceptsRigidPoseWithPrintRounding) {
  Pose p = rotated(0.3, {1e6, -2e5, 30});
  p.linear()(0, 1) += 3e-6;  // 6 significant digits as in poses.txt
  EXPECT_NO_THROW(checkRigidPose(p, "p", 1e-4));
}

TEST(PoseCheckTest, RejectsNonFiniteEntry) {
  Pose p = rotated(0.1, {1, 2, 3});
  p.translation().y() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(codeOf(p), ErrorCode::kFormat);
  p = rotated(0.1, {1, 2, 3});
  p.linear()(2, 2) = std::numeric_limits<double>::infinity();
  EXPECT_EQ(codeOf(p), ErrorCode::kFormat);
}

TEST(PoseCheckTest, RejectsNonOrthonormalRotation) {
  Pose p = rotated(0.2, {0, 0, 0});
  p.linear() *= 1.01;  // scaled
  EXPECT_EQ(codeOf(p), ErrorCode::kFormat);
  Pose q = rotated(0.2, {0, 0, 0});
  q.linear()(0, 1) += 0.01;  // sheared
  EXPECT_EQ(codeOf(q), ErrorCode::kFormat);
}

TEST(PoseCheckTest, RejectsReflection) {
  Pose p = rotated(0.2, {0, 0, 0});
  p.linear().col(2) *= -1.0;  // orthonormal, det = -1
  EXPECT_EQ(codeOf(p), ErrorCode::kFormat);
}

TEST(PoseCheckTest, RejectsBadLastRow) {
  Pose p = rotated(0.2, {0, 0, 0});
  p.matrix()(3, 0) = 0.5;
  EXPECT_EQ(codeOf(p), ErrorCode::kFormat);
}

TEST(PoseTableTest, ChecksEveryPoseAtConstructionNamingTheFrame) {
  std::vector<Pose> poses(3, Pose::Identity());
  poses[2].linear() *= 2.0;
  try {
    PoseTable table(poses, "poses.txt", 1e-4);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("frame 2"), std::string::npos) << e.what();
  }
}

TEST(PoseTableTest, MissingFrameIsAnErrorNotIdentity) {
  const PoseTable table(std::vector<Pose>(2, Pose::Identity()), "poses.txt", 1e-4);
  EXPECT_NO_THROW(table.at(1));
  try {
    table.at(2);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kMismatch);
    EXPECT_EQ(e.where(), "poses.txt");
  }
}

TEST(AlignmentOptionsTest, LoadsShippedConfig) {
  const auto options = loadAlignmentOptions(configPath("volume.yaml"));
  EXPECT_GT(options.rotation_tolerance, 0.0);
  EXPECT_LT(options.rotation_tolerance, 1e-2);
  EXPECT_DOUBLE_EQ(options.rotation_tolerance, AlignmentOptions{}.rotation_tolerance);  // no drift
  EXPECT_DOUBLE_EQ(options.min_range, AlignmentOptions{}.min_range);
  EXPECT_DOUBLE_EQ(options.max_range, AlignmentOptions{}.max_range);
}

TEST(AlignmentOptionsTest, RejectsMissingFileSectionAndBadValue) {
  testing::TempDir dir;
  EXPECT_THROW(loadAlignmentOptions((dir.path() / "none.yaml").string()), Error);
  const auto write = [&](const std::string& text) {
    const auto p = dir.path() / "a.yaml";
    std::ofstream(p) << text;
    return p.string();
  };
  auto code = [](const std::string& path) {
    try {
      loadAlignmentOptions(path);
    } catch (const Error& e) {
      return e.code();
    }
    return ErrorCode::kIo;
  };
  EXPECT_EQ(code(write("volume: {tau: 4}\n")), ErrorCode::kConfig);
  EXPECT_EQ(code(write("alignment: {rotation_tolerance: abc}\n")), ErrorCode::kConfig);
  EXPECT_EQ(code(write("alignment: {rotation_tolerance: -1}\n")), ErrorCode::kConfig);
  EXPECT_EQ(code(write("alignment: [\n")), ErrorCode::kConfig);
  const std::string range = "rotation_tolerance: 1.0e-4, ";
  EXPECT_EQ(code(write("alignment: {" + range + "max_range: 120}\n")), ErrorCode::kConfig);  // min_range missing
  EXPECT_EQ(code(write("alignment: {" + range + "min_range: 5, max_range: 5}\n")), ErrorCode::kConfig);
  EXPECT_EQ(code(write("alignment: {" + range + "min_range: -1, max_range: 5}\n")), ErrorCode::kConfig);
  EXPECT_EQ(code(write("alignment: {" + range + "min_range: 0, max_range: 1e9}\n")), ErrorCode::kConfig);
  EXPECT_NO_THROW(loadAlignmentOptions(write("alignment: {" + range + "min_range: 0, max_range: 200}\n")));
}

}  // namespace
}  // namespace pls4d::alignment
