#include "pls4d/synth/generator.hpp"

#include <map>
#include <set>

#include <gtest/gtest.h>

#include "pls4d/core/error.hpp"
#include "pls4d/core/ids.hpp"
#include "pls4d/core/label_config.hpp"

namespace pls4d::synth {
namespace {

// Small scans keep the tests fast: 64 beams x 400 steps, 8 frames.
SynthOptions smallOptions(std::uint64_t seed = 42) {
  SynthOptions o = loadDefaultSynthOptions();
  o.seed = seed;
  o.frames = 8;
  o.sensor.azimuth_steps = 400;
  // Dense traffic so that every class of thing shows up in a short drive.
  o.objects.moving_cars_per_100m = 6;
  o.objects.walking_persons_per_100m = 8;
  o.objects.bicyclists_per_100m = 3;
  o.objects.motorcyclists_per_100m = 3;
  return o;
}

TEST(SequenceGeneratorTest, IsDeterministicFromTheSeed) {
  const auto a = generateSequence(smallOptions(1));
  const auto b = generateSequence(smallOptions(1));
  const auto c = generateSequence(smallOptions(2));
  ASSERT_EQ(a.frames.size(), b.frames.size());
  for (std::size_t i = 0; i < a.frames.size(); ++i) {
    EXPECT_TRUE(a.frames[i].cloud == b.frames[i].cloud);
    EXPECT_EQ(a.frames[i].labels, b.frames[i].labels);
    EXPECT_TRUE(a.frames[i].pose.isApprox(b.frames[i].pose, 0.0));
  }
  EXPECT_FALSE(a.frames[0].cloud == c.frames[0].cloud);
}

TEST(SequenceGeneratorTest, OutputDoesNotDependOnTheThreadCount) {
  SynthOptions one = smallOptions(), two = smallOptions();
  one.num_threads = 1;
  two.num_threads = 2;
  SequenceGenerator g1(one), g2(two);
  for (std::size_t i : {0u, 5u}) {
    const auto f1 = g1.frame(i), f2 = g2.frame(i);
    EXPECT_TRUE(f1.cloud == f2.cloud);
    EXPECT_EQ(f1.labels, f2.labels);
  }
}

TEST(SequenceGeneratorTest, FramesDoNotDependOnTheOrderTheyAreAskedFor) {
  SequenceGenerator a(smallOptions()), b(smallOptions());
  const auto late = a.frame(6);
  (void)b.frame(0);
  EXPECT_TRUE(b.frame(6).cloud == late.cloud);
}

TEST(SequenceGeneratorTest, EachPointCarriesTheLabelOfWhatItHit) {
  SequenceGenerator gen(smallOptions());
  const auto& opts = gen.options();
  const LidarSimulator lidar(opts);
  const int steps = opts.sensor.azimuth_steps;
  for (std::size_t i : {0u, 7u}) {
    Scan scan;
    const auto frame = gen.frame(i, &scan);
    std::vector<Primitive> prims;
    gen.scene().primitivesAt(gen.time(i), prims);
    const Pose to_scene = gen.sceneOrigin() * frame.pose;
    const Eigen::Vector3f o = to_scene.translation().cast<float>();
    ASSERT_EQ(scan.primitives.size(), frame.cloud.size());
    std::size_t ground = 0, objects = 0;
    for (std::size_t k = 0; k < frame.cloud.size(); ++k) {
      const Eigen::Vector3f x = (to_scene * frame.cloud.xyz(k).cast<double>()).cast<float>();
      const float tol = 6.0f * static_cast<float>(opts.sensor.range_noise_sigma) + 0.02f;
      // Re-cast the point's ray against every primitive (no grid) and the ground plane.
      const auto ray = static_cast<int>(scan.rays[k]);
      const Eigen::Vector3f d = to_scene.linear().cast<float>() * lidar.direction(ray / steps, ray % steps);
      const float t_ground = d.z() < 0 ? -o.z() / d.z() : kNoHit;
      float t = kNoHit;
      const int expected = castBruteForce(prims, o, d, std::min(t_ground, static_cast<float>(opts.sensor.max_range)), t);
      ASSERT_EQ(scan.primitives[k], expected) << "point " << k;
      if (expected < 0) {
        ++ground;
        ASSERT_NEAR(x.z(), 0.0f, tol) << "point " << k;
        const Eigen::Vector3f g = o + t_ground * d;
        ASSERT_EQ(semanticOf(frame.labels[k]), gen.scene().road->groundClass(g.x(), g.y()) * 1u) << "point " << k;
        ASSERT_EQ(instanceOf(frame.labels[k]), 0u);
      } else {
        ++objects;
        const Primitive& p = prims[static_cast<std::size_t>(expected)];
        ASSERT_EQ(frame.labels[k], p.label) << "point " << k;
        ASSERT_LT(std::abs(surfaceDistance(p, x)), 3.0f * tol) << "point " << k;
      }
    }
    EXPECT_GT(ground, frame.cloud.size() / 3);
    EXPECT_GT(objects, frame.cloud.size() / 20);
  }
}

TEST(SequenceGeneratorTest, LabelsUseKnownRawIdsWithInstancesOnlyOnThings) {
  const auto labels = LabelConfig::loadDefault();
  const auto seq = generateSequence(smallOptions());
  std::set<std::uint32_t> seen;
  for (const auto& f : seq.frames)
    for (const std::uint32_t l : f.labels) {
      const std::uint32_t raw = semanticOf(l);
      seen.insert(raw);
      ASSERT_TRUE(labels.isKnownRaw(raw)) << raw;
      const int c = labels.toLearning(raw);
      ASSERT_NE(c, 0) << raw;
      EXPECT_EQ(instanceOf(l) != 0, labels.isThing(c)) << raw;
    }
  // Moving variants appear (raw ids 252..259).
  EXPECT_TRUE(std::any_of(seen.begin(), seen.end(), [](std::uint32_t r) { return r >= 252 && r <= 259; }));
  for (std::uint32_t stuff : {40u, 48u, 72u}) EXPECT_TRUE(seen.count(stuff)) << stuff;
}

TEST(SequenceGeneratorTest, AnInstanceKeepsItsSemanticClassOverTheSequence) {
  const auto seq = generateSequence(smallOptions());
  std::map<std::uint32_t, std::uint32_t> semantic_of;
  std::map<std::uint32_t, int> frames_seen;
  for (const auto& f : seq.frames) {
    std::set<std::uint32_t> in_frame;
    for (const std::uint32_t l : f.labels) {
      if (instanceOf(l) == 0) continue;
      const auto [it, inserted] = semantic_of.emplace(instanceOf(l), semanticOf(l));
      ASSERT_EQ(it->second, semanticOf(l)) << "instance " << instanceOf(l);
      in_frame.insert(instanceOf(l));
    }
    for (auto inst : in_frame) ++frames_seen[inst];
  }
  for (const auto& [inst, raw] : semantic_of) EXPECT_EQ(seq.objects[inst - 1].semantic, raw);
  // Most seen things are seen in more than one frame (tracks, not flicker).
  int multi = 0;
  for (const auto& [inst, n] : frames_seen) multi += n > 1;
  EXPECT_GT(multi, static_cast<int>(frames_seen.size()) / 2);
}

// Mean distance of an instance's points (moved to the scene's world frame with the frame's
// pose) to the object's primitives as they stood at t = 0.
double meanDistanceToStartPose(const SequenceGenerator& gen, const kitti::Frame& f, const std::vector<Primitive>& at0,
                               std::uint32_t instance) {
  const Pose to_scene = gen.sceneOrigin() * f.pose;
  double sum = 0;
  int n = 0;
  for (std::size_t k = 0; k < f.cloud.size(); ++k) {
    if (instanceOf(f.labels[k]) != instance) continue;
    const Eigen::Vector3f x = (to_scene * f.cloud.xyz(k).cast<double>()).cast<float>();
    float best = 1e9f;
    for (const auto& p : at0)
      if (instanceOf(p.label) == instance) best = std::min(best, std::abs(surfaceDistance(p, x)));
    sum += best;
    ++n;
  }
  return n ? sum / n : -1.0;
}

TEST(SequenceGeneratorTest, MovingThingsMoveInTheWorldAndParkedOnesDoNot) {
  SequenceGenerator gen(smallOptions());
  std::vector<Primitive> at0;
  gen.scene().primitivesAt(0.0, at0);
  const auto first = gen.frame(0), last = gen.frame(gen.size() - 1);
  std::set<std::uint32_t> in_first, both;
  for (auto l : first.labels)
    if (instanceOf(l)) in_first.insert(instanceOf(l));
  for (auto l : last.labels)
    if (in_first.count(instanceOf(l))) both.insert(instanceOf(l));
  int moving = 0, parked = 0;
  for (const auto inst : both) {
    const ObjectInfo& info = gen.scene().objects[inst - 1];
    const double d = meanDistanceToStartPose(gen, last, at0, inst);
    if (info.moving) {
      ++moving;
      EXPECT_GT(d, 0.3) << "moving instance " << inst << " (raw " << info.semantic << ")";
    } else {
      ++parked;
      EXPECT_LT(d, 0.1) << "parked instance " << inst << " (raw " << info.semantic << ")";
    }
  }
  EXPECT_GT(moving, 0);
  EXPECT_GT(parked, 0);
}

TEST(SequenceGeneratorTest, FirstPoseIsIdentityAndTheEgoDrivesForward) {
  const auto seq = generateSequence(smallOptions());
  EXPECT_TRUE(seq.frames.front().pose.isApprox(Pose::Identity(), 1e-12));
  const auto opts = smallOptions();
  const double expected = opts.ego.speed * (seq.frames.size() - 1) / opts.sensor.rate_hz;
  const Eigen::Vector3d travel = seq.frames.back().pose.translation();
  EXPECT_NEAR(travel.norm(), expected, 0.05 * expected);
  EXPECT_GT(travel.x(), 0.9 * travel.norm());  // LiDAR x is forward
  EXPECT_NEAR(travel.z(), 0.0, 1e-9);
  for (std::size_t i = 0; i < seq.frames.size(); ++i)
    EXPECT_DOUBLE_EQ(seq.frames[i].stamp, static_cast<double>(i) / opts.sensor.rate_hz);
}

TEST(SequenceGeneratorTest, DefaultScansHaveHundredToHundredThirtyThousandPoints) {
  SynthOptions o = loadDefaultSynthOptions();
  for (std::uint64_t seed : {0u, 1u, 2u}) {
    o.seed = seed;
    SequenceGenerator gen(o);
    for (std::size_t i : {std::size_t{0}, gen.size() - 1}) {
      const auto n = gen.frame(i).cloud.size();
      EXPECT_GE(n, 100000u) << "seed " << seed << " frame " << i;
      EXPECT_LE(n, 130000u) << "seed " << seed << " frame " << i;
    }
  }
}

TEST(SequenceGeneratorTest, RejectsAFrameOutsideTheSequence) {
  SequenceGenerator gen(smallOptions());
  EXPECT_THROW(gen.frame(gen.size()), Error);
}

TEST(SequenceGeneratorTest, RejectsInvalidOptions) {
  SynthOptions o = smallOptions();
  o.sensor.azimuth_steps = 0;
  EXPECT_THROW(SequenceGenerator{o}, Error);
}

TEST(SummaryTest, CountsFramesPointsAndSeenInstances) {
  const auto labels = LabelConfig::loadDefault();
  const auto seq = generateSequence(smallOptions());
  SummaryBuilder b(labels);
  b.beginSequence(seq.objects);
  std::set<std::uint32_t> seen;
  std::size_t lo = SIZE_MAX, hi = 0;
  for (const auto& f : seq.frames) {
    b.addFrame(f.labels);
    lo = std::min(lo, f.labels.size());
    hi = std::max(hi, f.labels.size());
    for (auto l : f.labels)
      if (instanceOf(l)) seen.insert(instanceOf(l));
  }
  b.endSequence();
  const auto s = b.finish(1.0);
  EXPECT_EQ(s.frames, seq.frames.size());
  EXPECT_EQ(s.points_min, lo);
  EXPECT_EQ(s.points_max, hi);
  std::size_t instances = 0;
  for (const auto& [c, n] : s.instances) instances += n[0] + n[1];
  EXPECT_EQ(instances, seen.size());
  EXPECT_NE(s.format(labels).find("car"), std::string::npos);
}

}  // namespace
}  // namespace pls4d::synth
