#include "pls4d/volume/volume_builder.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <set>

#include <gtest/gtest.h>

#include "pls4d/alignment/aligner.hpp"
#include "pls4d/core/error.hpp"

namespace pls4d::volume {
namespace {

// A drive of `frames` scans, 1.5 m apart with a slight turn; each scan has `n` points spread
// up to 70 m from its sensor, a quarter of them things (class 1) with high objectness.
struct Drive {
  std::vector<alignment::AlignedScan> scans;
  std::vector<ScanPredictions> predictions;
  std::vector<std::vector<std::uint32_t>> labels;

  Drive(std::size_t frames, std::size_t n, std::uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    alignment::Aligner aligner;
    for (std::size_t f = 0; f < frames; ++f) {
      PointCloud cloud;
      ScanPredictions p;
      std::vector<std::uint32_t> l;
      for (std::size_t i = 0; i < n; ++i) {
        // From 1 m: nearer points would be outside the validity range of the Aligner.
        const float r = 1.0f + 69.0f * std::sqrt(u(rng)), a = 6.2831853f * u(rng);
        cloud.push_back(r * std::cos(a), r * std::sin(a), -1.7f + 3.0f * u(rng), u(rng));
        const bool thing = i % 4 == 0;
        p.learning_class.push_back(thing ? 1 : 9);
        p.objectness.push_back(thing ? 0.6f + 0.4f * u(rng) : 0.2f * u(rng));
        l.push_back(static_cast<std::uint32_t>(f * 1000 + i % 1000));
      }
      Pose pose = Pose::Identity();
      pose.linear() = Eigen::AngleAxisd(0.05 * static_cast<double>(f), Eigen::Vector3d::UnitZ()).toRotationMatrix() *
                      Eigen::AngleAxisd(0.02, Eigen::Vector3d::UnitX()).toRotationMatrix();
      pose.translation() = Eigen::Vector3d(2e5 + 1.5 * static_cast<double>(f), 4e6, 100.0);
      scans.push_back(aligner.align({"08", static_cast<FrameIndex>(f)}, cloud, pose, 0.1 * static_cast<double>(f)));
      predictions.push_back(std::move(p));
      labels.push_back(std::move(l));
    }
  }

  // Window ending at `current`, tau scans (fewer at the start).
  std::vector<WindowScan> window(std::size_t current, int tau, bool with_labels = false) const {
    std::vector<WindowScan> w;
    for (int o = 0; o < tau && static_cast<int>(current) - o >= 0; ++o) {
      const std::size_t f = current - static_cast<std::size_t>(o);
      w.push_back({&scans[f], &predictions[f], with_labels ? &labels[f] : nullptr});
    }
    return w;
  }

  std::size_t withinRadius(std::size_t past, std::size_t current, double radius) const {
    const Eigen::Vector3d c = scans[current].sensorPosition();
    std::size_t k = 0;
    for (std::size_t i = 0; i < scans[past].size(); ++i) {
      k += (scans[past].world_points.xyz(i).cast<double>() - c).norm() <= radius ? 1 : 0;
    }
    return k;
  }
};

VolumeOptions options(Strategy s, int tau) {
  VolumeOptions o;
  o.strategy = s;
  o.tau = tau;
  return o;
}

std::size_t pointsAt(const Volume& v, std::size_t o) { return v.scan_begin[o + 1] - v.scan_begin[o]; }

TEST(VolumeBuilderTest, ImportanceTakesTheWholeCurrentScanAndTenPercentOfEachPastScanWithinRadius) {
  const Drive d(4, 20000, 1);
  const Volume v = VolumeBuilder(options(Strategy::kImportance, 4)).build(d.window(3, 4));
  ASSERT_EQ(v.frames, (std::vector<FrameIndex>{3, 2, 1, 0}));
  EXPECT_EQ(v.currentSize(), d.scans[3].size());
  for (std::size_t o = 1; o < 4; ++o) {
    const double expected = 0.1 * static_cast<double>(d.withinRadius(3 - o, 3, 51.0));
    EXPECT_NEAR(static_cast<double>(pointsAt(v, o)), expected, 1.0) << "offset " << o;
  }
  EXPECT_TRUE(v.skipped_offsets.empty());
}

TEST(VolumeBuilderTest, ImportanceChoosesHighObjectnessPointsProportionallyMore) {
  const Drive d(2, 40000, 2);
  const Volume v = VolumeBuilder(options(Strategy::kImportance, 2)).build(d.window(1, 2));
  // Expected share of things among the sampled points: their share of the total weight.
  const auto& p = d.predictions[0];
  const Eigen::Vector3d c = d.scans[1].sensorPosition();
  double thing_w = 0, all_w = 0;
  for (std::size_t i = 0; i < p.objectness.size(); ++i) {
    if ((d.scans[0].world_points.xyz(i).cast<double>() - c).norm() > 51.0) continue;
    const double w = p.objectness[i] + 0.1;
    all_w += w;
    if (p.learning_class[i] == 1) thing_w += w;
  }
  std::size_t things = 0;
  for (std::size_t j = v.scan_begin[1]; j < v.size(); ++j) things += p.learning_class[v.source_index[j]] == 1;
  const double share = static_cast<double>(things) / static_cast<double>(pointsAt(v, 1));
  EXPECT_NEAR(share, thing_w / all_w, 0.04);
  EXPECT_GT(share, 0.5);  // things are a quarter of the points but most of the sample
}

TEST(VolumeBuilderTest, PastPointsLieWithinTheRadiusAndTheCurrentScanIsWhole) {
  const Drive d(3, 10000, 3);
  VolumeOptions o = options(Strategy::kImportance, 3);
  o.radius = 20.0;
  o.ratio = 1.0;
  const Volume v = VolumeBuilder(o).build(d.window(2, 3));
  const Eigen::Vector3d c = d.scans[2].sensorPosition();
  for (std::size_t j = v.scan_begin[1]; j < v.size(); ++j) {
    const Eigen::Vector3d p(v.xyz[3 * j], v.xyz[3 * j + 1], v.xyz[3 * j + 2]);
    EXPECT_LE((p - c).norm(), 20.0 + 1e-3);
  }
  EXPECT_EQ(pointsAt(v, 1), d.withinRadius(1, 2, 20.0));  // ratio 1: all candidates
  EXPECT_EQ(v.currentSize(), d.scans[2].size());
}

TEST(VolumeBuilderTest, DecaySharesFollowExpOfTheTemporalIndex) {
  const Drive d(6, 30000, 4);
  const VolumeBuilder builder(options(Strategy::kDecay, 6));
  const Volume v = builder.build(d.window(5, 6));
  std::size_t total_base = 0;
  for (std::size_t o = 1; o < 6; ++o) total_base += static_cast<std::size_t>(std::llround(0.1 * static_cast<double>(d.withinRadius(5 - o, 5, 51.0))));
  double norm = 0;
  for (int i = 1; i <= 5; ++i) norm += std::exp(i);
  std::size_t total = 0;
  for (std::size_t o = 1; o < 6; ++o) {
    const double expected = static_cast<double>(total_base) * std::exp(static_cast<double>(6 - o)) / norm;
    EXPECT_NEAR(static_cast<double>(pointsAt(v, o)), expected, 1.0) << "offset " << o;
    total += pointsAt(v, o);
  }
  EXPECT_EQ(total, total_base);  // same budget as importance sampling
  EXPECT_NEAR(static_cast<double>(pointsAt(v, 1)) / static_cast<double>(pointsAt(v, 2)), std::exp(1.0), 0.05);
}

TEST(VolumeBuilderTest, PastCountsApportionExactlyAndCapAtCandidates) {
  const VolumeBuilder decay(options(Strategy::kDecay, 4));
  const auto c = decay.pastCounts({1000, 1000, 1000}, {100, 100, 100});
  EXPECT_EQ(c[0] + c[1] + c[2], 300u);
  EXPECT_GT(c[0], c[1]);
  EXPECT_GT(c[1], c[2]);
  const auto capped = decay.pastCounts({50, 1000, 1000}, {100, 100, 100});
  EXPECT_EQ(capped[0], 50u);
  const VolumeBuilder stride(options(Strategy::kStride, 6));
  const auto s = stride.pastCounts({1000, 1000, 1000, 1000, 1000}, {100, 100, 100, 100, 100});
  EXPECT_EQ(s, (std::vector<std::size_t>{167, 0, 167, 0, 166}));
}

TEST(VolumeBuilderTest, StrideSamplesOnlyOddOffsetsWithTheImportanceBudget) {
  const Drive d(6, 20000, 5);
  const Volume v = VolumeBuilder(options(Strategy::kStride, 6)).build(d.window(5, 6));
  const Volume imp = VolumeBuilder(options(Strategy::kImportance, 6)).build(d.window(5, 6));
  for (std::size_t j = v.currentSize(); j < v.size(); ++j) {
    EXPECT_EQ(static_cast<int>(v.t[j]) % 2, 1) << "point " << j;
  }
  EXPECT_EQ(pointsAt(v, 2), 0u);
  EXPECT_EQ(pointsAt(v, 4), 0u);
  EXPECT_GT(pointsAt(v, 1), 0u);
  EXPECT_GT(pointsAt(v, 5), 0u);
  EXPECT_EQ(v.skipped_offsets, (std::vector<int>{2, 4}));
  EXPECT_EQ(v.size(), imp.size());
  EXPECT_EQ(v.frames.size(), 6u);
}

TEST(VolumeBuilderTest, ThingStrategyTakesOnlyThingPointsAndRespectsTheBudget) {
  const Drive d(4, 10000, 6);
  VolumeOptions o = options(Strategy::kThing, 4);
  const Volume all = VolumeBuilder(o).build(d.window(3, 4));
  std::size_t expected = 0;
  for (std::size_t f = 0; f < 3; ++f) {
    const Eigen::Vector3d c = d.scans[3].sensorPosition();
    for (std::size_t i = 0; i < d.scans[f].size(); ++i) {
      if (d.predictions[f].learning_class[i] == 1 && (d.scans[f].world_points.xyz(i).cast<double>() - c).norm() <= 51.0) ++expected;
    }
  }
  EXPECT_EQ(all.size() - all.currentSize(), expected);
  o.thing_budget = 1000;
  const Volume capped = VolumeBuilder(o).build(d.window(3, 4));
  EXPECT_EQ(capped.size() - capped.currentSize(), 1000u);
  for (const Volume* v : {&all, &capped}) {
    for (std::size_t j = v->currentSize(); j < v->size(); ++j) {
      const auto f = v->source_frame[j];
      EXPECT_EQ(d.predictions[f].learning_class[v->source_index[j]], 1);
    }
  }
  // The cap is spread over the past scans, not taken from the first one.
  EXPECT_GT(pointsAt(capped, 3), 200u);
}

TEST(VolumeBuilderTest, TrainingModeSamplesAsManyPointsAsTheScanHasThings) {
  const Drive d(3, 8000, 7);
  VolumeOptions o = options(Strategy::kImportance, 3);
  o.mode = Mode::kTraining;
  o.radius = 1000.0;
  const Volume v = VolumeBuilder(o).build(d.window(2, 3));
  EXPECT_EQ(pointsAt(v, 1), 2000u);  // a quarter of 8000 are things
  EXPECT_EQ(pointsAt(v, 2), 2000u);
}

TEST(VolumeBuilderTest, EveryVolumePointMapsBackToItsRawPoint) {
  const Drive d(4, 5000, 8);
  for (Strategy s : {Strategy::kThing, Strategy::kImportance, Strategy::kDecay, Strategy::kStride}) {
    const Volume v = VolumeBuilder(options(s, 4)).build(d.window(3, 4, true));
    ASSERT_EQ(v.labels.size(), v.size());
    const Pose cur_inv = d.scans[3].pose_in_origin.inverse();
    std::set<std::pair<FrameIndex, std::uint32_t>> seen;
    for (std::size_t j = 0; j < v.size(); ++j) {
      const FrameIndex f = v.source_frame[j];
      const std::uint32_t i = v.source_index[j];
      ASSERT_LT(i, d.scans[f].size());
      EXPECT_TRUE(seen.insert({f, i}).second) << "duplicate raw point";
      EXPECT_EQ(v.frames[static_cast<std::size_t>(v.t[j])], f);
      const auto raw = d.scans[f].world_points.xyz(i);
      EXPECT_EQ(v.xyz[3 * j], raw.x());
      EXPECT_EQ(v.xyz[3 * j + 1], raw.y());
      EXPECT_EQ(v.xyz[3 * j + 2], raw.z());
      EXPECT_EQ(v.labels[j], d.labels[f][i]);
      // The raw point's remission in 1/255 steps (the drive's are uniform in [0, 1)).
      const float r = d.scans[f].world_points.remission(i);
      EXPECT_NEAR(remissionValue(v.remission[j]), r, 0.5f / 255.0f + 1e-6f);
      // z in the current sensor frame, computed independently.
      const double z = (cur_inv * raw.cast<double>()).z();
      EXPECT_NEAR(v.z_sensor[j], z, 2e-4);
    }
  }
}

TEST(VolumeBuilderTest, RemissionKeepsItsStepsAndClampsToTheUnitRange) {
  // KITTI's 0.01 steps survive the 1/255 steps: no two of its 100 values share a code.
  std::set<std::uint8_t> codes;
  for (int k = 0; k < 100; ++k) codes.insert(remissionCode(static_cast<float>(k) * 0.01f));
  EXPECT_EQ(codes.size(), 100u);
  EXPECT_EQ(remissionCode(0.0f), 0);
  EXPECT_EQ(remissionCode(1.0f), 255);
  EXPECT_EQ(remissionCode(0.5f), 128);
  EXPECT_EQ(remissionCode(-0.2f), 0);  // a sensor's out-of-range values are clamped
  EXPECT_EQ(remissionCode(37.0f), 255);
  EXPECT_EQ(remissionCode(std::nanf("")), 0);
  EXPECT_FLOAT_EQ(remissionValue(255), 1.0f);
}

// Invalid points (no position: outside the validity range) join no volume, neither from the
// current scan nor as past candidates; the current scan's raw size is kept for its labels.
TEST(VolumeBuilderTest, InvalidPointsJoinNoVolume) {
  Drive d(3, 2000, 7);
  for (auto& s : d.scans) {
    for (std::size_t i = 0; i < s.size(); i += 3) {
      float* p = s.world_points.data() + i * PointCloud::kStride;
      p[0] = p[1] = p[2] = std::numeric_limits<float>::quiet_NaN();
      ++s.invalid_points;
    }
  }
  const VolumeBuilder builder(options(Strategy::kImportance, 3));
  const Volume v = builder.build(d.window(2, 3));
  EXPECT_EQ(v.currentScanSize(), d.scans[2].size());
  EXPECT_EQ(v.currentSize(), d.scans[2].size() - d.scans[2].invalid_points);
  for (std::size_t k = 0; k < v.size(); ++k) {
    ASSERT_TRUE(std::isfinite(v.xyz[3 * k]) && std::isfinite(v.z_sensor[k])) << "volume point " << k;
    ASSERT_NE(v.source_index[k] % 3, 0u) << "volume point " << k << " is an invalid raw point";
  }
}

TEST(VolumeBuilderTest, IsDeterministicForASeed) {
  const Drive d(4, 8000, 9);
  VolumeOptions o = options(Strategy::kImportance, 4);
  const Volume a = VolumeBuilder(o).build(d.window(3, 4));
  const Volume b = VolumeBuilder(o).build(d.window(3, 4));
  EXPECT_EQ(a.source_index, b.source_index);
  EXPECT_EQ(a.xyz, b.xyz);
  o.seed = 43;
  EXPECT_NE(VolumeBuilder(o).build(d.window(3, 4)).source_index, a.source_index);
}

TEST(VolumeBuilderTest, APastScanGivesNestedSamplesInConsecutiveVolumes) {
  // Decay: frame 2 is at offset 1 of volume 3 (large share) and offset 2 of volume 4.
  const Drive d(5, 8000, 10);
  VolumeOptions o = options(Strategy::kDecay, 3);
  o.radius = 1000.0;  // same candidates in both volumes
  const Volume v3 = VolumeBuilder(o).build(d.window(3, 3));
  const Volume v4 = VolumeBuilder(o).build(d.window(4, 3));
  auto of = [](const Volume& v, std::size_t off) {
    return std::vector<std::uint32_t>(v.source_index.begin() + static_cast<std::ptrdiff_t>(v.scan_begin[off]),
                                      v.source_index.begin() + static_cast<std::ptrdiff_t>(v.scan_begin[off + 1]));
  };
  const auto big = of(v3, 1), small = of(v4, 2);
  ASSERT_GT(big.size(), small.size());
  EXPECT_TRUE(std::includes(big.begin(), big.end(), small.begin(), small.end()));
}

// The streaming sampler draws a volume ahead while the newest past scan's predictions are on
// their way (prepare), then finishes it with them: the volume must be the one build() gives.
TEST(VolumeBuilderTest, APreparedVolumeIsTheVolumeBuiltInOneGo) {
  const Drive d(5, 8000, 12);
  for (const Strategy s : {Strategy::kImportance, Strategy::kDecay, Strategy::kStride}) {
    for (const std::size_t current : {std::size_t{1}, std::size_t{2}, std::size_t{4}}) {
      const VolumeBuilder builder(options(s, 4));
      auto window = d.window(current, 4, true);
      const Volume whole = builder.build(window);
      auto without_newest = window;
      without_newest[1].predictions = nullptr;  // not in yet
      const auto prepared = builder.prepare(without_newest);
      ASSERT_TRUE(prepared.has_value()) << toString(s) << " frame " << current;
      EXPECT_TRUE(prepared->chosen[0].empty());  // the newest past scan is left for build()
      const Volume finished = builder.build(window, &*prepared);
      EXPECT_EQ(finished.source_index, whole.source_index) << toString(s) << " frame " << current;
      EXPECT_EQ(finished.scan_begin, whole.scan_begin);
      EXPECT_EQ(finished.xyz, whole.xyz);
      EXPECT_EQ(finished.labels, whole.labels);
      EXPECT_EQ(finished.z_sensor, whole.z_sensor);
      EXPECT_EQ(finished.skipped_offsets, whole.skipped_offsets);
    }
  }
}

TEST(VolumeBuilderTest, NothingIsPreparedWhereTheDrawCannotBeSplit) {
  const Drive d(4, 2000, 13);
  auto window = d.window(3, 4);
  window[1].predictions = nullptr;
  EXPECT_FALSE(VolumeBuilder(options(Strategy::kThing, 4)).prepare(window));  // one draw over all scans
  VolumeOptions training = options(Strategy::kImportance, 4);
  training.mode = Mode::kTraining;  // counts follow every scan's things
  EXPECT_FALSE(VolumeBuilder(training).prepare(window));
  EXPECT_FALSE(VolumeBuilder(options(Strategy::kImportance, 4)).prepare(d.window(0, 4)));  // no past scan
  auto older_missing = window;
  older_missing[2].predictions = nullptr;
  EXPECT_FALSE(VolumeBuilder(options(Strategy::kImportance, 4)).prepare(older_missing));
}

TEST(VolumeBuilderTest, AVolumePreparedForAnotherWindowIsRefused) {
  const Drive d(5, 2000, 14);
  const VolumeBuilder builder(options(Strategy::kImportance, 4));
  auto window = d.window(3, 4);
  window[1].predictions = nullptr;
  const auto prepared = builder.prepare(window);
  ASSERT_TRUE(prepared.has_value());
  try {
    builder.build(d.window(4, 4), &*prepared);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kMismatch);
    EXPECT_NE(std::string(e.what()).find("prepared for another window"), std::string::npos) << e.what();
  }
}

TEST(VolumeBuilderTest, StartOfSequenceAndTauOneGiveTheCurrentScanOnly) {
  const Drive d(2, 3000, 11);
  const Volume v = VolumeBuilder(options(Strategy::kImportance, 1)).build(d.window(1, 1));
  EXPECT_EQ(v.size(), d.scans[1].size());
  const Volume first = VolumeBuilder(options(Strategy::kDecay, 4)).build(d.window(0, 4));
  EXPECT_EQ(first.size(), d.scans[0].size());
  EXPECT_EQ(first.frames.size(), 1u);
}

TEST(VolumeBuilderTest, SubsampledVolumeAveragesFeaturesAndMapsBack) {
  const Drive d(3, 6000, 12);
  const Volume v = VolumeBuilder(options(Strategy::kImportance, 3)).build(d.window(2, 3, true));
  const GridResult g = subsampleVolume(v, 0.5f);
  ASSERT_EQ(g.point_to_voxel.size(), v.size());
  ASSERT_EQ(g.num_features, 2u);
  ASSERT_EQ(g.labels.size(), g.size());
  for (std::size_t k = 0; k < g.size(); ++k) {
    double t = 0;
    for (std::uint32_t j = g.offsets[k]; j < g.offsets[k + 1]; ++j) t += v.t[g.members[j]];
    EXPECT_NEAR(g.features[2 * k + 1], t / (g.offsets[k + 1] - g.offsets[k]), 1e-5);
  }
}

TEST(VolumeBuilderTest, SkippedStrideScansTakeLabelsFromTheNearestVolumePoints) {
  // Frames 0..2 see the same static world (no motion), so each raw point of the skipped scan
  // (offset 2) has a volume neighbour at the same place in the other scans.
  std::mt19937 rng(14);
  std::uniform_real_distribution<float> u(-20.0f, 20.0f);
  PointCloud world;
  std::vector<std::uint32_t> truth;
  for (int i = 0; i < 3000; ++i) {
    world.push_back(25.0f + u(rng), u(rng), 0.1f * u(rng), 0);  // all inside the validity range
    truth.push_back(static_cast<std::uint32_t>(i % 5));
  }
  alignment::Aligner aligner;
  std::vector<alignment::AlignedScan> scans;
  std::vector<ScanPredictions> preds(3, ScanPredictions{std::vector<float>(3000, 0.5f), std::vector<std::uint8_t>(3000, 9)});
  for (FrameIndex f = 0; f < 3; ++f) scans.push_back(aligner.align({"00", f}, world, Pose::Identity(), 0.0));
  VolumeOptions o = options(Strategy::kStride, 3);
  const Volume v = VolumeBuilder(o).build({{&scans[2], nullptr, nullptr}, {&scans[1], &preds[1], nullptr},
                                           {&scans[0], &preds[0], nullptr}});
  ASSERT_EQ(v.skipped_offsets, (std::vector<int>{2}));
  std::vector<std::uint32_t> volume_labels;
  for (std::size_t j = 0; j < v.size(); ++j) volume_labels.push_back(truth[v.source_index[j]]);
  EXPECT_EQ(labelsForScan(v, volume_labels, scans[0]), truth);
  EXPECT_THROW(labelsForScan(v, {1, 2}, scans[0]), Error);
}

TEST(VolumeBuilderTest, RejectsBadWindows) {
  Drive d(5, 500, 13);
  const VolumeBuilder b(options(Strategy::kImportance, 4));
  auto code = [&](const std::vector<WindowScan>& w) {
    try {
      b.build(w);
    } catch (const Error& e) {
      return e.code();
    }
    return ErrorCode::kIo;
  };
  EXPECT_EQ(code({}), ErrorCode::kInvalidArgument);
  EXPECT_EQ(code(d.window(4, 5)), ErrorCode::kInvalidArgument);  // more scans than tau
  auto w = d.window(3, 4);
  w[1].scan = nullptr;
  EXPECT_EQ(code(w), ErrorCode::kInvalidArgument);
  w = d.window(3, 4);
  w[2].predictions = nullptr;
  EXPECT_EQ(code(w), ErrorCode::kMismatch);
  ScanPredictions short_pred = d.predictions[1];
  short_pred.objectness.pop_back();
  w = d.window(3, 4);
  w[2].predictions = &short_pred;
  EXPECT_EQ(code(w), ErrorCode::kMismatch);
  for (float bad : {-0.1f, 1.5f, std::numeric_limits<float>::quiet_NaN()}) {
    ScanPredictions p = d.predictions[1];
    p.objectness[7] = bad;
    w = d.window(3, 4);
    w[2].predictions = &p;
    EXPECT_EQ(code(w), ErrorCode::kInvalidArgument) << bad;
  }
  std::vector<std::uint32_t> few_labels(3, 0);
  w = d.window(3, 4, true);
  w[1].labels = &few_labels;
  EXPECT_EQ(code(w), ErrorCode::kMismatch);
  alignment::AlignedScan other = d.scans[1];
  other.id.sequence = "09";
  w = d.window(3, 4);
  w[2].scan = &other;
  EXPECT_EQ(code(w), ErrorCode::kMismatch);
  VolumeOptions bad = options(Strategy::kImportance, 9);
  EXPECT_THROW(VolumeBuilder{bad}, Error);
}

}  // namespace
}  // namespace pls4d::volume
