#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "frame_builder.hpp"
#include "pls4d/core/error.hpp"
#include "pls4d/core/paths.hpp"
#include "pls4d/metrics/evaluator.hpp"
#include "pls4d/metrics/metrics_options.hpp"
#include "pls4d/metrics/report.hpp"

namespace pls4d::metrics {
namespace {

using namespace testing;

// A seeded random frame: a few cars and persons with noisy predictions and id changes.
FrameBuilder randomFrame(std::mt19937& rng, int t) {
  FrameBuilder f;
  std::uniform_int_distribution<int> size(20, 200), coin(0, 9);
  for (std::uint32_t id = 1; id <= 6; ++id) {
    const std::uint32_t sem = id % 2 ? kCar : kPerson;
    const std::uint32_t pid = 20 + id + (t > 3 && id == 2 ? 10 : 0);
    f.add(size(rng), sem, id, coin(rng) < 8 ? sem : kTruck, pid);
    f.add(size(rng) / 4, sem, id, kRoad, 0);
  }
  f.add(size(rng) * 3, kRoad, 0, kRoad, 0).add(size(rng), kBuilding, 0, coin(rng) < 5 ? kBuilding : kRoad, 0);
  f.add(size(rng), kUnlabelled, 0, kRoad, 0);
  return f;
}

void expectSameJson(const nlohmann::json& a, const nlohmann::json& b, const std::string& path) {
  ASSERT_EQ(a.type(), b.type()) << path;
  if (a.is_object()) {
    for (auto it = a.begin(); it != a.end(); ++it) expectSameJson(it.value(), b.at(it.key()), path + "." + it.key());
  } else if (a.is_array()) {
    ASSERT_EQ(a.size(), b.size()) << path;
    for (std::size_t i = 0; i < a.size(); ++i) expectSameJson(a[i], b[i], path + "[" + std::to_string(i) + "]");
  } else if (a.is_number_float()) {
    EXPECT_NEAR(a.get<double>(), b.get<double>(), 1e-12) << path;
  } else {
    EXPECT_EQ(a, b) << path;
  }
}

TEST(EvaluatorTest, MergeEqualsOneAccumulatorThatSawBoth) {
  const auto labels = LabelConfig::loadDefault();
  Evaluator all(labels), first(labels), second(labels);
  std::mt19937 rng(7);
  for (const char* seq : {"00", "01"}) {
    for (int t = 0; t < 8; ++t) {
      const auto f = randomFrame(rng, t);
      all.addFrame(seq, f.gt, f.pred);
      // The split cuts sequence 00 in the middle of its tubes.
      (std::string(seq) == "00" && t < 5 ? first : second).addFrame(seq, f.gt, f.pred);
    }
  }
  first.merge(second);
  expectSameJson(toJson(all.summary()), toJson(first.summary()), "summary");
  EXPECT_GT(all.summary().mots->ids[1] + all.summary().mots->ids[6], 0u);  // the split crossed a switch
}

TEST(EvaluatorTest, SummaryCanBeReadAtAnyMoment) {
  Evaluator ev(LabelConfig::loadDefault());
  EXPECT_EQ(ev.summary().frames, 0u);
  const auto f = FrameBuilder().same(100, kCar, 1).same(100, kRoad, 0);
  ev.addFrame("08", f.gt, f.pred);
  const auto s1 = ev.summary();
  ev.addFrame("08", f.gt, f.pred);
  EXPECT_EQ(s1.frames, 1u);
  EXPECT_EQ(ev.summary().frames, 2u);
  EXPECT_EQ(ev.summary().points, 400u);
}

TEST(EvaluatorTest, RejectsCountMismatch) {
  Evaluator ev(LabelConfig::loadDefault());
  const std::vector<std::uint32_t> gt(10, kRoad), pred(9, kRoad);
  try {
    ev.addFrame("08", gt, pred, "gt.label", "pred.label");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kMismatch);
    EXPECT_EQ(e.where(), "pred.label");
  }
}

TEST(EvaluatorTest, RejectsUnknownLabelIdNamingTheFile) {
  Evaluator ev(LabelConfig::loadDefault());
  std::vector<std::uint32_t> gt(10, kRoad), pred(10, kRoad);
  pred[7] = 333;
  try {
    ev.addFrame("08", gt, pred, "gt.label", "pred.label");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kFormat);
    EXPECT_EQ(e.where(), "pred.label");
    EXPECT_NE(e.message().find("333"), std::string::npos);
    EXPECT_NE(e.message().find("point 7"), std::string::npos);
  }
  gt[2] = encodeLabel(1000, 3);
  EXPECT_THROW(ev.addFrame("08", gt, std::vector<std::uint32_t>(10, kRoad), "gt.label", "p"), Error);
}

TEST(EvaluatorTest, MergeRejectsDifferentOptions) {
  MetricsOptions o;
  o.min_inst_points = 0;
  Evaluator a(LabelConfig::loadDefault()), b(LabelConfig::loadDefault(), o);
  EXPECT_THROW(a.merge(b), Error);
}

TEST(EvaluatorTest, JsonHasNullForUndefinedScores) {
  Evaluator ev(LabelConfig::loadDefault());
  const auto f = FrameBuilder().same(100, kRoad, 0);
  ev.addFrame("08", f.gt, f.pred);
  const auto j = toJson(ev.summary());
  EXPECT_TRUE(j["lstq"]["s_assoc"].is_null());
  EXPECT_DOUBLE_EQ(j["lstq"]["s_cls"].get<double>(), 1.0);
  EXPECT_NE(formatText(ev.summary()).find("LSTQ"), std::string::npos);
  EXPECT_NE(formatMarkdown(ev.summary()).find("| LSTQ |"), std::string::npos);
}

TEST(MetricSetTest, ParsesListsAndRejectsUnknownNames) {
  const auto m = MetricSet::parse("lstq,mots");
  EXPECT_TRUE(m.lstq);
  EXPECT_FALSE(m.panoptic);
  EXPECT_TRUE(m.mots);
  EXPECT_THROW(MetricSet::parse("lstq,motsa"), Error);
  EXPECT_THROW(MetricSet::parse(""), Error);
}

TEST(MetricsOptionsTest, LoadsTheShippedConfiguration) {
  const auto o = loadMetricsOptions(configPath("metrics.yaml"));
  EXPECT_EQ(o.min_inst_points, 50u);
  EXPECT_EQ(o.panoptic_min_points, 50u);
  EXPECT_EQ(o.mots_min_points, 50u);
  EXPECT_EQ(o.mots_min_pred_instance_id, 20u);
}

TEST(MetricsOptionsTest, RejectsBadValuesNamingTheKey) {
  auto expectConfigError = [](const std::string& text, const std::string& key) {
    try {
      parseMetricsOptions(text, "m.yaml");
      ADD_FAILURE() << "no error for " << text;
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::kConfig);
      EXPECT_NE(e.where().find(key), std::string::npos) << e.what();
    }
  };
  expectConfigError("lstq: {min_inst_points: -1}", "lstq.min_inst_points");
  expectConfigError("lstq: {min_inst_points: many}", "lstq.min_inst_points");
  expectConfigError("lstq: {min_inst_pionts: 3}", "lstq.min_inst_pionts");
  expectConfigError("tracking: {}", "tracking");
  expectConfigError("lstq: [1, 2", "m.yaml");
  expectConfigError("mots: {min_points: 3, min_points: 4}", "mots.min_points");  // repeated key
  expectConfigError("mots: 5", "mots");                                          // not a mapping
  EXPECT_THROW(loadMetricsOptions("/nonexistent/metrics.yaml"), Error);
}

TEST(MetricsOptionsTest, EmptyFileAndMissingKeysKeepTheDefaults) {
  const MetricsOptions d;
  for (const std::string text : {"", "# only a comment\n", "mots: {min_points: 7}\n"}) {
    const auto o = parseMetricsOptions(text, "m.yaml");
    EXPECT_EQ(o.min_inst_points, d.min_inst_points) << text;
    EXPECT_EQ(o.mots_min_pred_instance_id, d.mots_min_pred_instance_id) << text;
  }
  EXPECT_EQ(parseMetricsOptions("mots: {min_points: 7}\n", "m.yaml").mots_min_points, 7u);
}

}  // namespace
}  // namespace pls4d::metrics
