#include "pls4d/tracking/tracking_options.hpp"

#include <string>

#include <gtest/gtest.h>

#include "pls4d/core/error.hpp"
#include "pls4d/testing/test_paths.hpp"

namespace pls4d::tracking {
namespace {

const char* kValid = R"(
tracking:
  tracker: kalman
  min_output_points: 10
  first_track_id: 5
  association: {min_iou: 0.4, min_previous_points: 5, min_current_points: 6, centroid_gate_m: 1.5, max_age: 2}
  kalman:
    gate_m: 3.0
    min_hits: 3
    max_age: 4
    min_detection_points: 7
    process_noise_position: 0.2
    process_noise_velocity: 0.3
    process_noise_extent: 0.04
    measurement_noise_position: 0.5
    measurement_noise_extent: 0.6
    initial_velocity_variance: 20.0
)";

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  text.replace(text.find(from), from.size(), to);
  return text;
}

void expectConfigError(const std::string& yaml, const std::string& fragment) {
  try {
    parseTrackerOptions(yaml, "test.yaml");
    FAIL() << "expected an error mentioning '" << fragment << "'";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kConfig);
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("test.yaml"), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(TrackingOptionsTest, ShippedConfigLoadsWithReferenceValuesAndThoseOfTheFolds) {
  const auto o = loadDefaultTrackerOptions();
  EXPECT_EQ(o.tracker, TrackerKind::kAssociation);
  EXPECT_EQ(o.min_output_points, 25);
  // Chosen on the cross-validation folds (README); the reference's are 0.5, 2 m and 2 hits.
  EXPECT_DOUBLE_EQ(o.association.min_iou, 0.3);
  EXPECT_DOUBLE_EQ(o.kalman.gate_m, 3.0);
  EXPECT_EQ(o.kalman.min_hits, 1);
  EXPECT_EQ(o.association.min_previous_points, 25);
  EXPECT_EQ(o.association.min_current_points, 50);
  EXPECT_EQ(o.association.max_age, 5);
}

TEST(TrackingOptionsTest, ParsesEveryField) {
  const auto o = parseTrackerOptions(kValid, "test.yaml");
  EXPECT_EQ(o.tracker, TrackerKind::kKalman);
  EXPECT_EQ(o.min_output_points, 10);
  EXPECT_EQ(o.first_track_id, 5);
  EXPECT_DOUBLE_EQ(o.association.min_iou, 0.4);
  EXPECT_DOUBLE_EQ(o.association.centroid_gate_m, 1.5);
  EXPECT_EQ(o.association.min_previous_points, 5);
  EXPECT_EQ(o.association.min_current_points, 6);
  EXPECT_EQ(o.association.max_age, 2);
  EXPECT_DOUBLE_EQ(o.kalman.gate_m, 3.0);
  EXPECT_EQ(o.kalman.min_hits, 3);
  EXPECT_EQ(o.kalman.max_age, 4);
  EXPECT_EQ(o.kalman.min_detection_points, 7);
  EXPECT_DOUBLE_EQ(o.kalman.process_noise_position, 0.2);
  EXPECT_DOUBLE_EQ(o.kalman.process_noise_velocity, 0.3);
  EXPECT_DOUBLE_EQ(o.kalman.process_noise_extent, 0.04);
  EXPECT_DOUBLE_EQ(o.kalman.measurement_noise_position, 0.5);
  EXPECT_DOUBLE_EQ(o.kalman.measurement_noise_extent, 0.6);
  EXPECT_DOUBLE_EQ(o.kalman.initial_velocity_variance, 20.0);
}

TEST(TrackingOptionsTest, MissingFileIsIoError) {
  pls4d::testing::TempDir dir;
  try {
    loadTrackerOptions((dir.path() / "none.yaml").string());
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kIo);
  }
}

TEST(TrackingOptionsTest, RejectsMissingAndUnknownKeys) {
  expectConfigError("other: 1\n", "tracking");
  expectConfigError(replaced(kValid, "  min_output_points: 10\n", ""), "min_output_points");
  expectConfigError(replaced(kValid, "max_age: 2}", "maxage: 2}"), "association.max");
  expectConfigError(replaced(kValid, "    min_hits: 3\n", "    min_hits: 3\n    min_hitz: 1\n"), "kalman.min_hitz");
  expectConfigError(replaced(kValid, "  min_output_points: 10\n", "  min_output_points: 10\n  extra: 1\n"), "extra");
}

TEST(TrackingOptionsTest, RejectsBadValues) {
  expectConfigError(replaced(kValid, "tracker: kalman", "tracker: sort"), "tracker");
  expectConfigError(replaced(kValid, "min_iou: 0.4", "min_iou: 1.5"), "min_iou");
  expectConfigError(replaced(kValid, "centroid_gate_m: 1.5", "centroid_gate_m: -1"), "association.centroid_gate_m");
  expectConfigError(replaced(kValid, "min_output_points: 10", "min_output_points: -1"), "min_output_points");
  expectConfigError(replaced(kValid, "first_track_id: 5", "first_track_id: 0"), "first_track_id");
  expectConfigError(replaced(kValid, "first_track_id: 5", "first_track_id: 70000"), "first_track_id");
  expectConfigError(replaced(kValid, "gate_m: 3.0", "gate_m: 0"), "gate_m");
  expectConfigError(replaced(kValid, "min_hits: 3", "min_hits: 0"), "min_hits");
  expectConfigError(replaced(kValid, "max_age: 4", "max_age: many"), "max_age");
  expectConfigError(replaced(kValid, "initial_velocity_variance: 20.0", "initial_velocity_variance: -2"), "initial_velocity_variance");
}

}  // namespace pls4d::tracking
