#include "pls4d/volume/objectness_target.hpp"

#include <algorithm>
#include <random>

#include <gtest/gtest.h>

#include "pls4d/core/error.hpp"
#include "pls4d/core/ids.hpp"

namespace pls4d::volume {
namespace {

constexpr std::uint32_t kCar = 10, kPerson = 30, kRoad = 40;  // raw ids

TEST(ObjectnessTargetTest, IsOneAtTheBoxCentreAndZeroAtTheFarthestPointPerInstance) {
  const LabelConfig cfg = LabelConfig::loadDefault();
  PointCloud cloud;
  std::vector<std::uint32_t> labels;
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  // Car 1 around (10, 0, 0), 2 x 1 x 0.75 m; its box centre is a point of its own.
  cloud.push_back(10, 0, 0, 0);
  labels.push_back(encodeLabel(kCar, 1));
  for (int i = 0; i < 200; ++i) {
    cloud.push_back(10 + 2 * u(rng), u(rng), 0.75f * u(rng), 0);
    labels.push_back(encodeLabel(kCar, 1));
  }
  cloud.push_back(12, 1, 0.75f, 0);  // a box corner
  labels.push_back(encodeLabel(kCar, 1));
  cloud.push_back(8, -1, -0.75f, 0);
  labels.push_back(encodeLabel(kCar, 1));
  // A person with the same instance id but another class is another object.
  for (int i = 0; i < 50; ++i) {
    cloud.push_back(-5 + 0.3f * u(rng), 0.3f * u(rng), 0.9f * u(rng), 0);
    labels.push_back(encodeLabel(kPerson, 1));
  }
  // Road and a thing point without an instance id.
  cloud.push_back(0, 0, -1.7f, 0);
  labels.push_back(kRoad);
  cloud.push_back(3, 3, 0, 0);
  labels.push_back(encodeLabel(kCar, 0));

  const auto g = groundTruthObjectness(cloud, labels, cfg, 1.0f);
  ASSERT_EQ(g.size(), cloud.size());
  EXPECT_FLOAT_EQ(g[0], 1.0f);
  const std::size_t n = cloud.size();
  EXPECT_FLOAT_EQ(g[n - 2], 0.0f);
  EXPECT_FLOAT_EQ(g[n - 1], 0.0f);
  float car_min = 1, person_min = 1, person_max = 0;
  for (std::size_t i = 0; i < n - 2; ++i) {
    EXPECT_GE(g[i], 0.0f);
    EXPECT_LE(g[i], 1.0f);
    if (semanticOf(labels[i]) == kCar) car_min = std::min(car_min, g[i]);
    if (semanticOf(labels[i]) == kPerson) {
      person_min = std::min(person_min, g[i]);
      person_max = std::max(person_max, g[i]);
    }
  }
  EXPECT_FLOAT_EQ(car_min, 0.0f);
  EXPECT_NEAR(g[201], 0.0f, 1e-6);  // corner: the farthest point
  EXPECT_FLOAT_EQ(person_min, 0.0f);
  EXPECT_FLOAT_EQ(person_max, 1.0f);
  // Closer to the box centre (10, 0, 0) means higher objectness.
  for (std::size_t i = 1; i < 200; ++i) {
    const float di = (cloud.xyz(i) - Eigen::Vector3f(10, 0, 0)).norm();
    const float dj = (cloud.xyz(i + 1) - Eigen::Vector3f(10, 0, 0)).norm();
    if (di + 1e-3f < dj) {
      EXPECT_GT(g[i], g[i + 1]);
    }
    if (dj + 1e-3f < di) {
      EXPECT_LT(g[i], g[i + 1]);
    }
  }
}

TEST(ObjectnessTargetTest, GroundTruthPredictionsGiveLearningClasses) {
  const LabelConfig cfg = LabelConfig::loadDefault();
  PointCloud cloud(3);
  const std::vector<std::uint32_t> labels = {encodeLabel(kCar, 2), kRoad, 0};
  const auto p = groundTruthPredictions(cloud, labels, cfg, 1.0f);
  EXPECT_EQ(p.learning_class[0], cfg.toLearning(kCar));
  EXPECT_EQ(p.learning_class[1], cfg.toLearning(kRoad));
  EXPECT_EQ(p.learning_class[2], 0);
  EXPECT_FLOAT_EQ(p.objectness[0], 1.0f);  // a one-point instance
  EXPECT_FLOAT_EQ(p.objectness[1], 0.0f);
}

TEST(ObjectnessTargetTest, RejectsMismatchedLabelsAndBadSigma) {
  const LabelConfig cfg = LabelConfig::loadDefault();
  PointCloud cloud(2);
  EXPECT_THROW(groundTruthObjectness(cloud, {1}, cfg, 1.0f), Error);
  EXPECT_THROW(groundTruthObjectness(cloud, {1, 1}, cfg, 0.0f), Error);
}

}  // namespace
}  // namespace pls4d::volume
