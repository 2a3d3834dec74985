#include "pls4d/pipeline/class_prior.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "pls4d/core/error.hpp"

namespace pls4d::pipeline {
namespace {

TEST(ClassPriorTest, RarerClassesGetLowerLogitsInProportionToTheStrength) {
  const auto labels = LabelConfig::loadDefault();
  EXPECT_TRUE(classPriorBias(labels, 0.0).empty());
  const auto one = classPriorBias(labels, 1.0);
  const auto half = classPriorBias(labels, 0.5);
  ASSERT_EQ(one.size(), static_cast<std::size_t>(labels.numClasses() - 1));
  // Index c - 1 is learning class c: road (9) far above motorcyclist (8), car (1) above bicycle (2).
  EXPECT_GT(one[8] - one[7], 5.0f);
  EXPECT_GT(one[0], one[1]);
  // The difference of two classes' biases is the strength times the log of their share ratio.
  const auto& s = labels.learningShares();
  EXPECT_NEAR(one[8] - one[0], std::log(s[9] / s[1]), 1e-4);
  for (std::size_t c = 0; c < one.size(); ++c) EXPECT_NEAR(half[c], 0.5f * one[c], 1e-4f) << c;
  EXPECT_NEAR(std::accumulate(one.begin(), one.end(), 0.0), 0.0, 1e-3);  // centred
}

TEST(ClassPriorTest, APriorWithoutSharesOrABadStrengthIsAClearError) {
  const auto no_content = LabelConfig::parse(R"(
labels: {0: unlabeled, 10: car, 40: road}
color_map: {0: [0, 0, 0], 10: [245, 150, 100], 40: [255, 0, 255]}
learning_map: {0: 0, 10: 1, 40: 9}
learning_map_inv: {0: 0, 1: 10, 2: 0, 3: 0, 4: 0, 5: 0, 6: 0, 7: 0, 8: 0, 9: 40}
learning_ignore: {0: true, 1: false, 9: false}
)",
                                             "labels.yaml");
  EXPECT_TRUE(classPriorBias(no_content, 0.0).empty());
  try {
    classPriorBias(no_content, 1.0);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kConfig);
    EXPECT_NE(std::string(e.what()).find("labels.yaml: content"), std::string::npos) << e.what();
  }
  EXPECT_THROW(classPriorBias(LabelConfig::loadDefault(), -0.5), Error);
  EXPECT_THROW(classPriorBias(LabelConfig::loadDefault(), std::nan("")), Error);
}

}  // namespace
}  // namespace pls4d::pipeline
