#include "pls4d/volume/fallback_predictions.hpp"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "pls4d/core/error.hpp"

namespace pls4d::volume {
namespace {

alignment::AlignedScan line(FrameIndex frame, std::size_t n, float dx) {
  alignment::AlignedScan s;
  s.id = {"00", frame};
  for (std::size_t i = 0; i < n; ++i) s.world_points.push_back(static_cast<float>(i) + dx, 0.0f, 0.0f, 0.1f);
  return s;
}

TEST(FallbackPredictionsTest, EachPointTakesItsNearestKnownPointsObjectnessAndClass) {
  const auto known = line(0, 10, 0.0f);
  ScanPredictions p;
  for (std::size_t i = 0; i < 10; ++i) {
    p.objectness.push_back(0.1f * static_cast<float>(i));
    p.learning_class.push_back(static_cast<std::uint8_t>(i % 3));
  }
  const auto moved = line(1, 10, 0.3f);  // 0.3 m on: point i is still nearest to known point i
  const auto s = nearestPredictions(moved, known, p);
  ASSERT_EQ(s.objectness.size(), 10u);
  for (std::size_t i = 0; i < 10; ++i) {
    EXPECT_FLOAT_EQ(s.objectness[i], p.objectness[i]) << i;
    EXPECT_EQ(s.learning_class[i], p.learning_class[i]) << i;
  }
  const auto further = line(1, 10, 0.7f);  // 0.7 m on: point i is nearest to known point i + 1
  const auto t = nearestPredictions(further, known, p);
  for (std::size_t i = 0; i + 1 < 10; ++i) EXPECT_FLOAT_EQ(t.objectness[i], p.objectness[i + 1]) << i;
}

TEST(FallbackPredictionsTest, PointsWithoutAPositionNeitherGiveNorTakePredictions) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  auto known = line(0, 3, 0.0f);
  known.world_points.data()[1 * PointCloud::kStride] = nan;  // known point 1 (at x = 1) has no position
  ScanPredictions p{{0.2f, 0.9f, 0.4f}, {1, 2, 3}};
  auto scan = line(1, 3, 0.0f);
  scan.world_points.data()[2 * PointCloud::kStride] = nan;
  const auto s = nearestPredictions(scan, known, p);
  EXPECT_FLOAT_EQ(s.objectness[0], 0.2f);
  EXPECT_FLOAT_EQ(s.objectness[1], 0.2f);  // x = 1: known point 1 is out, 0 and 2 are as near
  EXPECT_EQ(s.learning_class[1], 1);       // (the lower index wins the tie)
  EXPECT_FLOAT_EQ(s.objectness[2], 0.0f);  // no position: nothing
  EXPECT_EQ(s.learning_class[2], 0);
}

TEST(FallbackPredictionsTest, UniformWhenNothingIsKnownAndAMismatchIsNamed) {
  const auto u = uniformPredictions(5);
  EXPECT_EQ(u.objectness, std::vector<float>(5, 0.0f));
  EXPECT_EQ(u.learning_class, std::vector<std::uint8_t>(5, 0));
  auto none = line(0, 2, 0.0f);
  for (std::size_t i = 0; i < 2; ++i) none.world_points.data()[i * PointCloud::kStride] = std::nanf("");
  const auto s = nearestPredictions(line(1, 4, 0.0f), none, ScanPredictions{{1.0f, 1.0f}, {1, 1}});
  EXPECT_EQ(s.objectness, std::vector<float>(4, 0.0f));
  try {
    nearestPredictions(line(1, 4, 0.0f), line(0, 3, 0.0f), ScanPredictions{{1.0f}, {1}});
    ADD_FAILURE() << "no error for predictions of 1 point for a scan of 3";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kMismatch);
    EXPECT_NE(std::string(e.what()).find("frame 0"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace pls4d::volume
