#include <filesystem>
#include <random>

#include <gtest/gtest.h>

#include "pls4d/kitti/files.hpp"
#include "pls4d/metrics/evaluator.hpp"
#include "pls4d/testing/test_paths.hpp"

namespace pls4d::metrics {
namespace {

namespace fs = std::filesystem;

std::vector<std::pair<std::string, std::vector<std::uint32_t>>> realLabels(const fs::path& root) {
  std::vector<std::pair<std::string, std::vector<std::uint32_t>>> out;
  for (const char* seq : {"00", "04", "06", "07"}) {
    for (int i = 0; i < 10; ++i)
      out.emplace_back(seq, kitti::readLabels(root / "sequences" / seq / "labels" / (kitti::frameName(i) + ".label")));
  }
  return out;
}

TEST(RealDataTest, GroundTruthAgainstItself) {
  PLS4D_REQUIRE_REAL_DATA(root);
  const auto frames = realLabels(root);
  MetricsOptions zero;
  zero.min_inst_points = 0;
  Evaluator at50(LabelConfig::loadDefault()), at0(LabelConfig::loadDefault(), zero);
  const auto lut = LabelConfig::loadDefault().learningLut();
  for (const auto& [seq, labels] : frames) {
    // These sequences reuse an instance id for objects of different classes; predicted tubes
    // are class-agnostic, so the prediction makes ids unique per class (id * 32 + class).
    auto pred = labels;
    for (auto& l : pred)
      if (instanceOf(l) != 0) l = encodeLabel(semanticOf(l), instanceOf(l) * 32 + lut[semanticOf(l)]);
    at50.addFrame(seq, labels, pred);
    at0.addFrame(seq, labels, pred);
  }
  const auto s50 = at50.summary(), s0 = at0.summary();
  // The reference's quirk: predicted tubes keep the small segments the ground truth drops.
  EXPECT_LT(s50.lstq->s_assoc, 1.0);
  EXPECT_GT(s50.lstq->s_assoc, 0.9);
  EXPECT_DOUBLE_EQ(s0.lstq->s_assoc, 1.0);
  EXPECT_DOUBLE_EQ(s0.lstq->s_cls, 1.0);
  for (int c = 1; c < 20; ++c) EXPECT_EQ(s50.panoptic->fp[c], 0u) << c;
  for (int c = 1; c <= 8; ++c) EXPECT_EQ(s50.mots->ids[c], 0u) << c;
}

TEST(RealDataTest, PerturbedPredictionScoresLower) {
  PLS4D_REQUIRE_REAL_DATA(root);
  const auto frames = realLabels(root);
  MetricsOptions zero;
  zero.min_inst_points = 0;
  Evaluator exact(LabelConfig::loadDefault(), zero), noisy(LabelConfig::loadDefault(), zero);
  std::mt19937 rng(3);
  std::bernoulli_distribution flip(0.1);
  for (std::size_t f = 0; f < frames.size(); ++f) {
    const auto& [seq, labels] = frames[f];
    auto pred = labels;
    for (auto& l : pred) {
      if (flip(rng)) l = 40;                                                 // some points become road
      if ((l >> 16) != 0 && f % 10 >= 5) l = encodeLabel(l & 0xFFFF, (l >> 16) + 1000);  // ids switch mid-sequence
    }
    exact.addFrame(seq, labels, labels);
    noisy.addFrame(seq, labels, pred);
  }
  const auto e = exact.summary(), n = noisy.summary();
  EXPECT_LT(n.lstq->s_assoc, 0.75);
  EXPECT_GT(n.lstq->s_assoc, 0.3);
  EXPECT_LT(n.lstq->s_cls, e.lstq->s_cls);
  EXPECT_LT(n.panoptic->pq, e.panoptic->pq);
  EXPECT_GT(n.mots->ids[1], 0u);
}

}  // namespace
}  // namespace pls4d::metrics
