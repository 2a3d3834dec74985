#include <cstring>
#include <fstream>

#include <gtest/gtest.h>

#include "pls4d/core/error.hpp"
#include "pls4d/kitti/files.hpp"
#include "pls4d/testing/test_paths.hpp"

namespace pls4d::kitti {
namespace {

const char* kP0 =
    "P0: 7.188560000000e+02 0.000000000000e+00 6.071928000000e+02 0.000000000000e+00 0.000000000000e+00 "
    "7.188560000000e+02 1.852157000000e+02 0.000000000000e+00 0.000000000000e+00 0.000000000000e+00 "
    "1.000000000000e+00 0.000000000000e+00\n";
const char* kTr =
    "Tr: 4.276802385584e-04 -9.999672484946e-01 -8.084491683471e-03 -1.198459927713e-02 -7.210626507497e-03 "
    "8.081198471645e-03 -9.999413164504e-01 -5.403984729748e-02 9.999738645903e-01 4.859485810390e-04 "
    "-7.206933692422e-03 -2.921968648686e-01\n";

std::filesystem::path writeCalibText(const testing::TempDir& dir, const std::string& text) {
  const auto file = dir.path() / "calib.txt";
  std::ofstream(file) << text;
  return file;
}

Error errorOf(const std::filesystem::path& file) {
  try {
    readCalib(file);
  } catch (const Error& e) {
    return e;
  }
  ADD_FAILURE() << "no Error for " << file;
  return Error(ErrorCode::kIo, "", "");
}

TEST(CalibFileTest, ReadsProjectionsAndTr) {
  testing::TempDir dir;
  const auto calib = readCalib(writeCalibText(dir, std::string(kP0) + kTr));
  ASSERT_EQ(calib.projections.count("P0"), 1u);
  EXPECT_EQ(calib.projections.at("P0")(0, 2), 607.1928);
  EXPECT_EQ(calib.velo_to_cam.matrix()(2, 3), -2.921968648686e-01);
  EXPECT_EQ(calib.velo_to_cam.matrix()(0, 1), -9.999672484946e-01);
  EXPECT_EQ(calib.velo_to_cam.matrix().row(3), Eigen::RowVector4d(0, 0, 0, 1));
}

TEST(CalibFileTest, RoundTripsBitExact) {
  testing::TempDir dir;
  const auto calib = readCalib(writeCalibText(dir, std::string(kP0) + kTr));
  writeCalib(dir.path() / "out" / "calib.txt", calib);
  const auto back = readCalib(dir.path() / "out" / "calib.txt");
  EXPECT_EQ(std::memcmp(back.velo_to_cam.matrix().data(), calib.velo_to_cam.matrix().data(), 16 * sizeof(double)), 0);
  ASSERT_EQ(back.projections.size(), 1u);
  EXPECT_EQ(back.projections.at("P0"), calib.projections.at("P0"));
}

TEST(CalibFileTest, RejectsMissingTr) {
  testing::TempDir dir;
  const auto file = writeCalibText(dir, kP0);
  const Error e = errorOf(file);
  EXPECT_EQ(e.code(), ErrorCode::kFormat);
  EXPECT_EQ(e.where(), file.string());
  EXPECT_NE(e.message().find("Tr"), std::string::npos) << e.what();
}

TEST(CalibFileTest, RejectsMalformedNumberNamingLine) {
  testing::TempDir dir;
  const auto file = writeCalibText(dir, std::string(kP0) + "Tr: 1 0 0 0 0 1 0 0 0 0 1 0.0.1\n");
  const Error e = errorOf(file);
  EXPECT_EQ(e.code(), ErrorCode::kFormat);
  EXPECT_NE(e.where().find(file.string() + ":2"), std::string::npos) << e.what();
  EXPECT_NE(e.message().find("0.0.1"), std::string::npos) << e.what();
}

TEST(CalibFileTest, RejectsWrongCountOfNumbers) {
  testing::TempDir dir;
  const auto file = writeCalibText(dir, std::string(kP0) + "Tr: 1 0 0 0 0 1 0 0 0 0 1\n");
  const Error e = errorOf(file);
  EXPECT_EQ(e.where(), file.string() + ":2");
  EXPECT_NE(e.message().find("found 11"), std::string::npos) << e.what();
}

TEST(CalibFileTest, RejectsLineWithoutKeyAndDuplicateKeys) {
  testing::TempDir dir;
  EXPECT_THROW(readCalib(writeCalibText(dir, std::string(kTr) + "1 2 3\n")), Error);
  EXPECT_THROW(readCalib(writeCalibText(dir, std::string(kTr) + kTr)), Error);
}

TEST(CalibFileTest, RejectsMissingFile) {
  testing::TempDir dir;
  EXPECT_EQ(errorOf(dir.path() / "calib.txt").code(), ErrorCode::kIo);
}

}  // namespace
}  // namespace pls4d::kitti
