#include "pls4d/synth/synth_options.hpp"

#include <fstream>
#include <sstream>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "pls4d/core/error.hpp"
#include "pls4d/core/label_config.hpp"
#include "pls4d/core/paths.hpp"

namespace pls4d::synth {
namespace {

std::string shippedText() {
  std::ifstream in(configPath("synth.yaml"));
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  if (pos != std::string::npos) text.replace(pos, from.size(), to);
  return text;
}

void expectError(const std::string& yaml, ErrorCode code, const std::string& fragment) {
  try {
    parseSynthOptions(yaml, "test.yaml");
    FAIL() << "expected an error mentioning '" << fragment << "'";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), code) << e.what();
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("test.yaml"), std::string::npos) << e.what();
  }
}

TEST(SynthOptionsTest, LoadsTheShippedConfiguration) {
  const SynthOptions o = loadDefaultSynthOptions();
  EXPECT_GT(o.frames, 0);
  EXPECT_GT(o.sensor.num_beams, 0);
  EXPECT_LT(o.sensor.elevation_min_deg, o.sensor.elevation_max_deg);
  EXPECT_EQ(o.calibration.projections.size(), 4u);
  EXPECT_FALSE(o.remission.empty());
}

TEST(SynthOptionsTest, ShippedTrIsARigidTransform) {
  const SynthOptions o = loadDefaultSynthOptions();
  Eigen::Matrix3d r;
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) r(i, k) = o.calibration.velo_to_cam[static_cast<std::size_t>(i * 4 + k)];
  EXPECT_NEAR((r * r.transpose() - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-5);
  EXPECT_NEAR(r.determinant(), 1.0, 1e-5);
}

TEST(SynthOptionsTest, RemissionTableUsesOnlyKnownRawIds) {
  const auto labels = LabelConfig::loadDefault();
  for (const auto& [raw, value] : loadDefaultSynthOptions().remission) EXPECT_TRUE(labels.isKnownRaw(raw)) << raw;
}

TEST(SynthOptionsTest, RejectsAMissingKeyNamingIt) {
  expectError(replaced(shippedText(), "  num_beams: 64\n", ""), ErrorCode::kConfig, "sensor.num_beams");
}

TEST(SynthOptionsTest, RejectsAnUnknownKey) {
  expectError(replaced(shippedText(), "  num_beams: 64\n", "  num_beams: 64\n  num_beamz: 3\n"), ErrorCode::kConfig,
              "sensor.num_beamz");
}

TEST(SynthOptionsTest, RejectsAnUnknownSection) {
  expectError(shippedText() + "extra: {a: 1}\n", ErrorCode::kConfig, "extra");
}

TEST(SynthOptionsTest, RejectsAValueOutOfRange) {
  expectError(replaced(shippedText(), "  num_beams: 64", "  num_beams: 0"), ErrorCode::kConfig, "sensor.num_beams");
  expectError(replaced(shippedText(), "dropout_probability: 0.02", "dropout_probability: 1.5"), ErrorCode::kConfig,
              "dropout_probability");
}

TEST(SynthOptionsTest, RejectsANonNumber) {
  expectError(replaced(shippedText(), "  speed: 8.0", "  speed: fast"), ErrorCode::kConfig, "ego.speed");
}

TEST(SynthOptionsTest, RejectsATrWithoutTwelveNumbers) {
  expectError(replaced(shippedText(), "Tr: [4.276802385584e-04, ", "Tr: ["), ErrorCode::kConfig, "calibration.Tr");
}

TEST(SynthOptionsTest, RejectsARepeatedKeyOrRawId) {
  // yaml-cpp keeps both entries and returns the first: the second would be silently ignored.
  expectError(replaced(shippedText(), "  num_beams: 64\n", "  num_beams: 64\n  num_beams: 32\n"), ErrorCode::kConfig,
              "sensor.num_beams");
  expectError(replaced(shippedText(), "  10: 0.30", "  10: 0.30\n  10: 0.5"), ErrorCode::kConfig, "remission.10");
}

TEST(SynthOptionsTest, RejectsBadYamlSyntax) { expectError("sensor: [1, 2", ErrorCode::kConfig, "YAML"); }

TEST(SynthOptionsTest, RejectsAMissingFile) {
  try {
    loadSynthOptions("/nonexistent/synth.yaml");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kIo);
    EXPECT_NE(std::string(e.what()).find("/nonexistent/synth.yaml"), std::string::npos);
  }
}

TEST(SynthOptionsTest, ValidateRejectsBadProgrammaticOptions) {
  SynthOptions o = loadDefaultSynthOptions();
  o.frames = 0;
  EXPECT_THROW(validate(o), Error);
}

}  // namespace
}  // namespace pls4d::synth
