#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "pls4d/core/error.hpp"
#include "pls4d/core/paths.hpp"
#include "pls4d/model/architecture.hpp"
#include "pls4d/model/class_weights.hpp"
#include "pls4d/model/train_config.hpp"

namespace pls4d::model {
namespace {

const char* kTiny = R"(architecture:
  format_version: 1
  first_grid: 0.2
  max_neighbors: [8, 8]
  first_features: 8
  encoder: [simple, resnetb, resnetb_strided, resnetb]
  feature_dim: 8
  embedding_dim: 4
)";

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  return text.replace(pos, from.size(), to);
}

void expectConfigError(const std::string& yaml, const std::string& field) {
  try {
    parseArchitecture(yaml, "test.yaml");
    FAIL() << "no error for " << field;
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kConfig);
    EXPECT_NE(e.where().find(field), std::string::npos) << e.what();
  }
}

TEST(ArchitectureTest, EveryShippedModelConfigLoads) {
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(configPath("model"))) {
    if (entry.path().extension() != ".yaml") continue;
    const auto a = loadArchitecture(entry.path().string());
    EXPECT_EQ(a.numLevels(), a.numStrided() + 1) << entry.path();
    EXPECT_FALSE(a.yaml_text.empty());
    ++count;
  }
  EXPECT_GE(count, 2);
}

TEST(ArchitectureTest, CpuSmallIsTheDefault) {
  const auto a = loadShippedArchitecture();
  EXPECT_NE(a.source.find("cpu_small"), std::string::npos);
  EXPECT_EQ(a.in_features, 2);
  EXPECT_EQ(a.num_classes, 19);
}

TEST(ArchitectureTest, LevelGeometryDoublesPerLevel) {
  const auto a = parseArchitecture(kTiny, "tiny");
  EXPECT_DOUBLE_EQ(a.grid(1), 2 * a.grid(0));
  EXPECT_DOUBLE_EQ(a.radius(1), a.conv_radius * a.grid(1));
  EXPECT_DOUBLE_EQ(a.extent(0), a.kernel_extent * a.grid(0));
}

TEST(ArchitectureTest, MissingFileIsAnIoError) {
  try {
    loadArchitecture("/nonexistent/model.yaml");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kIo);
    EXPECT_EQ(e.where(), "/nonexistent/model.yaml");
  }
}

TEST(ArchitectureTest, RejectsUnknownFieldsByName) {
  expectConfigError(std::string(kTiny) + "  dropout: 0.5\n", "architecture.dropout");
}

TEST(ArchitectureTest, RejectsRepeatedAndUnknownTopLevelKeys) {
  expectConfigError(std::string(kTiny) + "  feature_dim: 16\n", "architecture.feature_dim");
  expectConfigError(std::string(kTiny) + "extra: 1\n", "test.yaml: extra");
}

TEST(ArchitectureTest, AbsentOptionalFieldsKeepTheirDefaultsAndPresentOnesAreChecked) {
  const auto a = parseArchitecture(kTiny, "tiny");
  EXPECT_EQ(a.kernel_points, Architecture{}.kernel_points);
  EXPECT_DOUBLE_EQ(a.bn_momentum, Architecture{}.bn_momentum);
  EXPECT_EQ(parseArchitecture(std::string(kTiny) + "  kernel_points: 9\n", "tiny").kernel_points, 9);
  expectConfigError(std::string(kTiny) + "  bn_momentum: 1.5\n", "architecture.bn_momentum");
  expectConfigError(std::string(kTiny) + "  kernel_points: many\n", "architecture.kernel_points");
}

TEST(ArchitectureTest, RejectsMissingRequiredField) {
  expectConfigError(replaced(kTiny, "  feature_dim: 8\n", ""), "architecture.feature_dim");
}

TEST(ArchitectureTest, RejectsUnknownBlockKind) {
  expectConfigError(replaced(kTiny, "resnetb_strided", "deformable"), "architecture.encoder[2]");
}

TEST(ArchitectureTest, RejectsNeighbourListNotMatchingLevels) {
  expectConfigError(replaced(kTiny, "[8, 8]", "[8, 8, 8]"), "architecture.max_neighbors");
}

TEST(ArchitectureTest, RejectsOtherFormatVersion) {
  expectConfigError(replaced(kTiny, "format_version: 1", "format_version: 2"), "architecture.format_version");
}

TEST(ArchitectureTest, RejectsNonPositiveGridAndBadTypes) {
  expectConfigError(replaced(kTiny, "first_grid: 0.2", "first_grid: -0.2"), "architecture.first_grid");
  expectConfigError(replaced(kTiny, "first_features: 8", "first_features: wide"), "architecture.first_features");
  expectConfigError(replaced(kTiny, "first_features: 8", "first_features: 10"), "architecture.first_features");
}

TEST(ArchitectureTest, RejectsYamlSyntaxErrors) {
  try {
    parseArchitecture("architecture: [unclosed", "broken.yaml");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kConfig);
    EXPECT_EQ(e.where(), "broken.yaml");
  }
}

TEST(ArchitectureTest, FirstDifferenceNamesTheField) {
  const auto a = parseArchitecture(kTiny, "a");
  EXPECT_EQ(firstDifference(a, a), "");
  const auto b = parseArchitecture(replaced(kTiny, "embedding_dim: 4", "embedding_dim: 6"), "b");
  EXPECT_EQ(firstDifference(a, b), "embedding_dim");
}

TEST(ArchitectureTest, InputsAreNamedOrFollowFromTheirCount) {
  const auto plain = parseArchitecture(kTiny, "a");  // the reference's [1, z]
  EXPECT_EQ(plain.inputs, (std::vector<InputFeature>{InputFeature::kOne, InputFeature::kSensorZ}));
  const auto one = parseArchitecture(replaced(kTiny, "first_grid", "in_features: 1\n  first_grid"), "one");
  EXPECT_EQ(one.inputs, std::vector<InputFeature>{InputFeature::kOne});
  const auto named = parseArchitecture(replaced(kTiny, "first_grid", "inputs: [one, z, remission, time]\n  first_grid"), "n");
  EXPECT_EQ(named.in_features, 4);
  EXPECT_TRUE(named.reads(InputFeature::kRemission));
  EXPECT_FALSE(plain.reads(InputFeature::kRemission));
  EXPECT_EQ(firstDifference(plain, named), "in_features");
  const auto shipped = loadShippedArchitecture("cpu_small_remission");
  EXPECT_EQ(shipped.inputs.back(), InputFeature::kRemission);
  EXPECT_EQ(firstDifference(shipped, loadShippedArchitecture()), "in_features");
}

TEST(ArchitectureTest, RejectsInputsItCannotName) {
  expectConfigError(replaced(kTiny, "first_grid", "inputs: [one, colour]\n  first_grid"), "inputs[1]");
  expectConfigError(replaced(kTiny, "first_grid", "inputs: [one, z, z]\n  first_grid"), "inputs");
  expectConfigError(replaced(kTiny, "first_grid", "inputs: []\n  first_grid"), "inputs");
  expectConfigError(replaced(kTiny, "first_grid", "in_features: 2\n  inputs: [one]\n  first_grid"), "in_features");
  expectConfigError(replaced(kTiny, "first_grid", "in_features: 3\n  first_grid"), "in_features");
}

TEST(ArchitectureTest, AppendedInputsWidenAnArchitectureAndNothingElseDoes) {
  const auto plain = parseArchitecture(kTiny, "a");
  const auto wide = parseArchitecture(replaced(kTiny, "first_grid", "inputs: [one, z, remission]\n  first_grid"), "w");
  EXPECT_TRUE(inputsWiden(plain, wide));
  EXPECT_FALSE(inputsWiden(wide, plain));
  EXPECT_FALSE(inputsWiden(plain, plain));
  // Another order is no widening: the stored columns would feed other inputs.
  EXPECT_FALSE(inputsWiden(plain, parseArchitecture(replaced(kTiny, "first_grid", "inputs: [z, one, remission]\n  first_grid"), "o")));
  // Nor is a network that differs in anything else.
  EXPECT_FALSE(inputsWiden(plain, parseArchitecture(replaced(replaced(kTiny, "first_grid", "inputs: [one, z, time]\n  first_grid"),
                                                             "embedding_dim: 4", "embedding_dim: 6"), "e")));
}

TEST(TrainConfigTest, ShippedTrainConfigLoadsAndNamesALoadableModel) {
  const auto c = loadTrainConfig(configPath("train.yaml"));
  EXPECT_GT(c.iterations, c.pretrain_iterations);
  EXPECT_NO_THROW(loadArchitecture(modelConfigPath(c)));
}

std::string shippedTrainText() {
  std::ifstream in(configPath("train.yaml"));
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void expectTrainError(const std::string& yaml, const std::string& field) {
  try {
    parseTrainConfig(yaml, "train.yaml");
    FAIL() << "no error for " << field;
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kConfig);
    EXPECT_NE(e.where().find(field), std::string::npos) << e.what();
  }
}

TEST(TrainConfigTest, RejectsPretrainingLongerThanTraining) {
  expectTrainError(replaced(shippedTrainText(), "pretrain_iterations: ", "pretrain_iterations: 9999999 #"),
                   "train.pretrain_iterations");
}

TEST(TrainConfigTest, RejectsUnknownAndMissingLossFields) {
  expectTrainError(replaced(shippedTrainText(), "losses:\n", "losses:\n  focal: 1\n"), "losses.focal");
  expectTrainError(replaced(shippedTrainText(), "  seed_objectness: 0.9\n", ""), "losses.seed_objectness");
}

TEST(TrainConfigTest, RejectsInvertedScaleRange) {
  expectTrainError(replaced(shippedTrainText(), "scale_max: 1.2", "scale_max: 0.5"), "train.scale_max");
}

TEST(TrainConfigTest, ClassWeightingAndPointDropoutAreReadAndChecked) {
  const auto shipped = parseTrainConfig(shippedTrainText(), "train.yaml");
  EXPECT_EQ(shipped.losses.class_weighting, ClassWeighting::kInverseSqrtFrequency);
  EXPECT_GT(shipped.point_dropout, 0.0);
  // Configurations written before these keys keep the old behaviour.
  auto old = replaced(shippedTrainText(), "  class_weighting: ", "  # ");
  old = replaced(old, "  point_dropout: ", "  # ");
  const auto c = parseTrainConfig(old, "old.yaml");
  EXPECT_EQ(c.losses.class_weighting, ClassWeighting::kNone);
  EXPECT_EQ(c.point_dropout, 0.0);
  expectTrainError(replaced(shippedTrainText(), "class_weighting: inverse_sqrt_frequency", "class_weighting: focal"),
                   "losses.class_weighting");
  expectTrainError(replaced(shippedTrainText(), "point_dropout: ", "point_dropout: 1.5 #"), "train.point_dropout");
  expectTrainError(replaced(shippedTrainText(), "max_class_weight: ", "max_class_weight: 0.5 #"),
                   "losses.max_class_weight");
}

TEST(TrainConfigTest, SceneMixIsReadAndChecked) {
  const auto mix = parseTrainConfig(replaced(shippedTrainText(), "  scene_mix: ", "  scene_mix: 0.5 #"), "t.yaml");
  EXPECT_DOUBLE_EQ(mix.scene_mix, 0.5);
  EXPECT_DOUBLE_EQ(mix.scene_mix_min_width_deg, 90.0);
  EXPECT_DOUBLE_EQ(mix.scene_mix_max_width_deg, 180.0);
  // Absent: off.
  EXPECT_EQ(parseTrainConfig(replaced(shippedTrainText(), "  scene_mix: ", "  # "), "old.yaml").scene_mix, 0.0);
  expectTrainError(replaced(shippedTrainText(), "  scene_mix: ", "  scene_mix: 1.5 #"), "train.scene_mix");
  expectTrainError(replaced(shippedTrainText(), "  scene_mix_max_width_deg: 180", "  scene_mix_max_width_deg: 45"),
                   "train.scene_mix_max_width_deg");
  // A mixed volume has no scans whose predictions own-prediction sampling could remember.
  auto own = replaced(shippedTrainText(), "  past_scan_sampling: ground_truth", "  past_scan_sampling: own_predictions");
  expectTrainError(replaced(own, "  scene_mix: ", "  scene_mix: 0.5 #"), "train.scene_mix");
}

TEST(TrainConfigTest, PastScanSamplingIsReadAndChecked) {
  // Absent, the reference's: ground truth.
  EXPECT_EQ(parseTrainConfig(replaced(shippedTrainText(), "  past_scan_sampling: ", "  # "), "old.yaml").past_scan_sampling,
            PastScanSampling::kGroundTruth);
  const auto own = parseTrainConfig(
      replaced(shippedTrainText(), "  past_scan_sampling: ground_truth", "  past_scan_sampling: own_predictions"), "t.yaml");
  EXPECT_EQ(own.past_scan_sampling, PastScanSampling::kOwnPredictions);
  EXPECT_STREQ(toString(own.past_scan_sampling), "own_predictions");
  expectTrainError(replaced(shippedTrainText(), "  past_scan_sampling: ground_truth", "  past_scan_sampling: predicted"),
                   "train.past_scan_sampling");
}

TEST(ClassWeightsTest, RareClassesWeighMoreAndALabelledPointWeighsOneOnAverage) {
  // Class 1: 100 points, class 2: 10000, class 3: none.
  const std::vector<std::uint64_t> counts{5000, 100, 10000, 0};
  const auto w = classWeights(counts, ClassWeighting::kInverseSqrtFrequency, 50.0);
  ASSERT_EQ(w.size(), 4u);
  EXPECT_EQ(w[0], 0.0);
  EXPECT_NEAR(w[1] / w[2], 10.0, 1e-9);  // sqrt(10000 / 100)
  EXPECT_NEAR((100 * w[1] + 10000 * w[2]) / 10100, 1.0, 1e-9);
  EXPECT_EQ(w[3], 1.0);  // absent: neutral
  // The cap.
  const auto capped = classWeights(counts, ClassWeighting::kInverseSqrtFrequency, 2.0);
  EXPECT_EQ(capped[1], 2.0);
  EXPECT_NEAR(capped[2], w[2], 1e-12);
  EXPECT_TRUE(classWeights(counts, ClassWeighting::kNone, 50.0).empty());
}

TEST(ClassWeightsTest, UnknownWeightingIsAConfigErrorNamingTheField) {
  EXPECT_EQ(parseClassWeighting("none", "x"), ClassWeighting::kNone);
  try {
    parseClassWeighting("inverse", "train.yaml: losses.class_weighting");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kConfig);
    EXPECT_NE(std::string(e.what()).find("losses.class_weighting"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace pls4d::model
