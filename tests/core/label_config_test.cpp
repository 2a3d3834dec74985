#include "pls4d/core/label_config.hpp"

#include <gtest/gtest.h>

#include "pls4d/core/error.hpp"

namespace pls4d {
namespace {

const char* kMinimal = R"(
labels: {0: unlabeled, 10: car, 40: road, 252: moving-car}
color_map: {0: [0, 0, 0], 10: [245, 150, 100], 40: [255, 0, 255], 252: [245, 150, 100]}
learning_map: {0: 0, 10: 1, 40: 9, 252: 1}
learning_map_inv: {0: 0, 1: 10, 2: 0, 3: 0, 4: 0, 5: 0, 6: 0, 7: 0, 8: 0, 9: 40}
learning_ignore: {0: true, 1: false, 9: false}
)";

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  text.replace(text.find(from), from.size(), to);
  return text;
}

void expectConfigError(const std::string& yaml, const std::string& fragment) {
  try {
    LabelConfig::parse(yaml, "test.yaml");
    FAIL() << "expected an error mentioning '" << fragment << "'";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kConfig);
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("test.yaml"), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(LabelConfigTest, ShippedConfigLoads) {
  const auto cfg = LabelConfig::loadDefault();
  EXPECT_EQ(cfg.numClasses(), 20);
  EXPECT_EQ(cfg.toLearning(10), 1);    // car
  EXPECT_EQ(cfg.toLearning(252), 1);   // moving-car -> car
  EXPECT_EQ(cfg.toLearning(259), 5);   // moving-other-vehicle -> other-vehicle
  EXPECT_EQ(cfg.toLearning(40), 9);    // road
  EXPECT_EQ(cfg.toLearning(1), 0);     // outlier ignored
  EXPECT_EQ(cfg.toLearning(12345), LabelConfig::kUnknown);
  EXPECT_EQ(cfg.toRaw(1), 10u);
  EXPECT_EQ(cfg.toRaw(19), 81u);
  EXPECT_EQ(cfg.className(8), "motorcyclist");
  EXPECT_TRUE(cfg.isThing(8));
  EXPECT_FALSE(cfg.isThing(9));
  EXPECT_TRUE(cfg.isIgnored(0));
  EXPECT_FALSE(cfg.isIgnored(1));
  EXPECT_EQ(cfg.split("valid"), std::vector<std::string>{"08"});
  EXPECT_EQ(cfg.colorBgr(10), (std::array<std::uint8_t, 3>{245, 150, 100}));
}

TEST(LabelConfigTest, EveryRawIdMapsBackToItsClassThroughInverse) {
  const auto cfg = LabelConfig::loadDefault();
  for (int c = 0; c < cfg.numClasses(); ++c) EXPECT_EQ(cfg.toLearning(cfg.toRaw(c)), c) << "class " << c;
}

TEST(LabelConfigTest, MinimalConfigParses) {
  const auto cfg = LabelConfig::parse(kMinimal, "test.yaml");
  EXPECT_EQ(cfg.numClasses(), 10);
  EXPECT_EQ(cfg.toLearningChecked(252, "x"), 1);
  EXPECT_THROW(cfg.toLearningChecked(11, "frame 3"), Error);
}

TEST(LabelConfigTest, ContentSumsToLearningClassShares) {
  const auto none = LabelConfig::parse(kMinimal, "test.yaml");
  EXPECT_TRUE(none.learningShares().empty());
  const auto cfg = LabelConfig::parse(std::string(kMinimal) + "content: {0: 0.1, 10: 0.2, 40: 0.6, 252: 0.1}\n", "test.yaml");
  ASSERT_EQ(cfg.learningShares().size(), 10u);
  EXPECT_DOUBLE_EQ(cfg.learningShares()[1], 0.3);  // car and moving-car
  EXPECT_DOUBLE_EQ(cfg.learningShares()[9], 0.6);
  EXPECT_DOUBLE_EQ(cfg.learningShares()[2], 0.0);
  // The shipped file: road is far commoner than motorcyclist.
  const auto shipped = LabelConfig::loadDefault();
  ASSERT_EQ(shipped.learningShares().size(), 20u);
  EXPECT_GT(shipped.learningShares()[9], 100 * shipped.learningShares()[8]);
}

TEST(LabelConfigTest, BadContentIsNamed) {
  expectConfigError(std::string(kMinimal) + "content: {10: 1.5}\n", "content.10");
  expectConfigError(std::string(kMinimal) + "content: {10: lots}\n", "content.10");
  expectConfigError(std::string(kMinimal) + "content: {11: 0.1}\n", "unknown raw id 11");
}

TEST(LabelConfigTest, MissingSectionIsNamed) {
  expectConfigError(replaced(kMinimal, "learning_ignore", "learning_ignored"), "missing section 'learning_ignore'");
}

TEST(LabelConfigTest, DuplicateKeyIsNamed) {
  expectConfigError(replaced(kMinimal, "learning_map: {0: 0,", "learning_map: {0: 0, 0: 1,"), "duplicate key 0");
}

TEST(LabelConfigTest, UnknownRawIdInLearningMapIsNamed) {
  expectConfigError(replaced(kMinimal, "learning_map: {0: 0,", "learning_map: {0: 0, 77: 3,"), "unknown raw id 77");
}

TEST(LabelConfigTest, UnknownRawIdInInverseIsNamed) {
  expectConfigError(replaced(kMinimal, "1: 10, 2: 0", "1: 11, 2: 0"), "unknown raw id 11");
}

TEST(LabelConfigTest, ClassWithoutInverseIsNamed) {
  expectConfigError(replaced(kMinimal, "8: 0, 9: 40", "9: 40"), "class 8 has no entry");
}

TEST(LabelConfigTest, SyntaxErrorIsNamed) { expectConfigError("labels: {0: [", "YAML syntax"); }

TEST(LabelConfigTest, MissingFileIsIoError) {
  try {
    LabelConfig::load("/nonexistent/semantic-kitti.yaml");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kIo);
    EXPECT_EQ(e.where(), "/nonexistent/semantic-kitti.yaml");
  }
}

}  // namespace pls4d
