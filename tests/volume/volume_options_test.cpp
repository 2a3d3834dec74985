#include "pls4d/volume/volume_options.hpp"

#include <fstream>

#include <gtest/gtest.h>

#include "pls4d/core/error.hpp"
#include "pls4d/core/paths.hpp"
#include "pls4d/testing/test_paths.hpp"

namespace pls4d::volume {
namespace {

const char* const kValid =
    "volume:\n  strategy: decay\n  tau: 6\n  ratio: 0.2\n  offset: 0.1\n  radius: 40\n  thing_budget: 1000\n"
    "  voxel_size: 0.1\n  seed: 7\n  mode: training\n  objectness_sigma: 1.0\n  missing_predictions: uniform\n";

TEST(VolumeOptionsTest, LoadsTheShippedConfig) {
  const VolumeOptions o = loadVolumeOptions(configPath("volume.yaml"));
  EXPECT_GE(o.tau, 1);
  EXPECT_LE(o.tau, 8);
  EXPECT_GT(o.voxel_size, 0.0f);
  EXPECT_NO_THROW(validate(o, "shipped"));
}

TEST(VolumeOptionsTest, ShippedConfigMatchesTheDocumentedDefaults) {
  // The header documents the defaults; the YAML is where values live: they must not drift.
  const VolumeOptions o = loadVolumeOptions(configPath("volume.yaml"));
  const VolumeOptions d;
  EXPECT_EQ(o.strategy, d.strategy);
  EXPECT_EQ(o.tau, d.tau);
  EXPECT_DOUBLE_EQ(o.ratio, d.ratio);
  EXPECT_DOUBLE_EQ(o.offset, d.offset);
  EXPECT_DOUBLE_EQ(o.radius, d.radius);
  EXPECT_EQ(o.thing_budget, d.thing_budget);
  EXPECT_FLOAT_EQ(o.voxel_size, d.voxel_size);
  EXPECT_EQ(o.seed, d.seed);
  EXPECT_EQ(o.mode, d.mode);
  EXPECT_FLOAT_EQ(o.objectness_sigma, d.objectness_sigma);
  EXPECT_EQ(o.missing_predictions, d.missing_predictions);
}

TEST(VolumeOptionsTest, ReadsEveryField) {
  testing::TempDir dir;
  const auto path = (dir.path() / "v.yaml").string();
  std::ofstream(path) << kValid;
  const VolumeOptions o = loadVolumeOptions(path);
  EXPECT_EQ(o.strategy, Strategy::kDecay);
  EXPECT_EQ(o.tau, 6);
  EXPECT_DOUBLE_EQ(o.ratio, 0.2);
  EXPECT_DOUBLE_EQ(o.radius, 40.0);
  EXPECT_EQ(o.thing_budget, 1000u);
  EXPECT_FLOAT_EQ(o.voxel_size, 0.1f);
  EXPECT_EQ(o.seed, 7u);
  EXPECT_EQ(o.mode, Mode::kTraining);
  EXPECT_EQ(o.missing_predictions, MissingPredictions::kUniform);
}

TEST(VolumeOptionsTest, RejectsBadValuesNamingTheField) {
  testing::TempDir dir;
  const auto path = (dir.path() / "v.yaml").string();
  auto expectField = [&](const std::string& from, const std::string& to, const std::string& field) {
    std::string text = kValid;
    text.replace(text.find(from), from.size(), to);
    std::ofstream(path) << text;
    try {
      loadVolumeOptions(path);
      ADD_FAILURE() << "no error for " << to;
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::kConfig);
      EXPECT_NE(e.where().find(field), std::string::npos) << e.where();
    }
  };
  expectField("tau: 6", "tau: 0", "tau");
  expectField("tau: 6", "tau: 9", "tau");
  expectField("tau: 6", "tau: six", "tau");
  expectField("strategy: decay", "strategy: random", "strategy");
  expectField("mode: training", "mode: test", "mode");
  expectField("missing_predictions: uniform", "missing_predictions: cut", "missing_predictions");
  expectField("  missing_predictions: uniform\n", "", "missing_predictions");
  expectField("ratio: 0.2", "ratio: 1.5", "ratio");
  expectField("offset: 0.1", "offset: 0", "offset");
  expectField("radius: 40", "radius: -1", "radius");
  expectField("thing_budget: 1000", "thing_budget: 0", "thing_budget");
  expectField("voxel_size: 0.1", "voxel_size: 0", "voxel_size");
  expectField("  seed: 7\n", "", "seed");
  expectField("  seed: 7\n", "  seed: 7\n  sed: 8\n", "sed");               // unknown key (a typo)
  expectField("  seed: 7\n", "  seed: 7\n  seed: 8\n", "seed");             // duplicate key
}

TEST(VolumeOptionsTest, RejectsMissingFileAndSection) {
  testing::TempDir dir;
  EXPECT_THROW(loadVolumeOptions((dir.path() / "none.yaml").string()), Error);
  const auto path = (dir.path() / "v.yaml").string();
  std::ofstream(path) << "alignment: {rotation_tolerance: 1.0e-4}\n";
  EXPECT_THROW(loadVolumeOptions(path), Error);
}

}  // namespace
}  // namespace pls4d::volume
