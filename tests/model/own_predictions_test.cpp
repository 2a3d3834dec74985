#include "pls4d/model/own_predictions.hpp"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "pls4d/core/error.hpp"

namespace pls4d::model {
namespace {

// Frame 1's volume: 3 current points (raw 0, 2, 3 of a 4-point scan; raw 1 invalid) and 2 points
// of frame 0. Grid input: the 5 volume points and one pasted point (origin 99); voxels: {0: raw 0
// and the past point 3}, {1: raw 2}, {2: raw 3 and the pasted point}, {3: past point 4}.
volume::Volume twoScans() {
  volume::Volume v;
  v.sequence = "00";
  v.frames = {1, 0};
  v.scan_begin = {0, 3, 5};
  v.xyz.assign(15, 0.0f);
  v.t = {0, 0, 0, 1, 1};
  v.source_frame = {1, 1, 1, 0, 0};
  v.source_index = {0, 2, 3, 1, 2};
  v.current_scan_size = 4;
  return v;
}

volume::ScanPredictions truthOf(std::size_t n, float objectness, std::uint8_t cls) {
  return {std::vector<float>(n, objectness), std::vector<std::uint8_t>(n, cls)};
}

TEST(OwnPredictionsTest, TheCurrentScansPointsInTheCropTakeTheirVoxelsPrediction) {
  OwnPredictions own;
  own.addSequence({truthOf(4, 0.25f, 9), truthOf(4, 0.25f, 9)});
  const auto v = twoScans();
  const std::vector<std::uint32_t> origin = {0, 1, 2, 3, 4, 99};
  const std::vector<std::uint32_t> voxel = {0, 1, 2, 0, 3, 2};
  // The crop holds voxels 2, 0 and 3 (rows 0, 1, 2), not voxel 1.
  const std::vector<std::size_t> crop = {2, 0, 3};
  const float objectness[] = {0.9f, 0.6f, 0.1f};
  const std::int64_t classes[] = {1, 2, 13};
  own.remember(0, 1, v, origin, voxel, 4, {&crop, objectness, classes});
  const auto& now = own.frames(0)[1];
  EXPECT_EQ(now.objectness, (std::vector<float>{0.6f, 0.25f, 0.25f, 0.9f}));  // raw 2: outside the crop
  EXPECT_EQ(now.learning_class, (std::vector<std::uint8_t>{2, 9, 9, 1}));
  // The past scan's points are that scan's predictions from when it was current: untouched.
  EXPECT_EQ(own.frames(0)[0].objectness, std::vector<float>(4, 0.25f));
  EXPECT_EQ(own.frames(0)[0].learning_class, std::vector<std::uint8_t>(4, 9));
}

TEST(OwnPredictionsTest, ANonFiniteObjectnessChangesNothingAndValuesStayInRange) {
  OwnPredictions own;
  own.addSequence({truthOf(4, 0.25f, 9), truthOf(4, 0.25f, 9)});
  const auto v = twoScans();
  const std::vector<std::uint32_t> origin = {0, 1, 2};
  const std::vector<std::uint32_t> voxel = {0, 1, 2};
  const std::vector<std::size_t> crop = {0, 1, 2};
  const float objectness[] = {std::numeric_limits<float>::quiet_NaN(), 1.5f, -0.5f};
  const std::int64_t classes[] = {1, 2, 3};
  own.remember(0, 1, v, origin, voxel, 3, {&crop, objectness, classes});
  const auto& now = own.frames(0)[1];
  EXPECT_EQ(now.objectness, (std::vector<float>{0.25f, 0.25f, 1.0f, 0.0f}));
  EXPECT_EQ(now.learning_class, (std::vector<std::uint8_t>{9, 9, 2, 3}));
}

TEST(OwnPredictionsTest, ArraysThatDisagreeAreRefusedByName) {
  OwnPredictions own;
  own.addSequence({truthOf(4, 0.25f, 9), truthOf(4, 0.25f, 9)});
  const auto v = twoScans();
  const std::vector<std::size_t> crop = {0};
  const float objectness[] = {0.5f};
  const std::int64_t classes[] = {1};
  const auto expectRefused = [&](const std::vector<std::uint32_t>& origin, const std::vector<std::uint32_t>& voxel,
                                 std::size_t voxels, const std::vector<std::size_t>& c, const std::string& what) {
    try {
      own.remember(0, 1, v, origin, voxel, voxels, {&c, objectness, classes});
      ADD_FAILURE() << "accepted: " << what;
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::kInvalidArgument);
      EXPECT_NE(e.where().find(what), std::string::npos) << e.what();
    }
  };
  expectRefused({0, 1}, {0}, 1, crop, "point_to_voxel");
  expectRefused({0}, {5}, 1, crop, "point_to_voxel");
  expectRefused({0}, {0}, 1, {3}, "crop");
  auto big = v;
  big.source_index[0] = 7;  // beyond the 4-point scan
  try {
    own.remember(0, 1, big, {0}, {0}, 1, {&crop, objectness, classes});
    ADD_FAILURE() << "a raw index beyond the scan was accepted";
  } catch (const Error& e) {
    EXPECT_NE(e.where().find("source_index"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace pls4d::model
