#include "pls4d/alignment/aligner.hpp"
#include "pls4d/alignment/transform_scan.hpp"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "pls4d/core/error.hpp"

namespace pls4d::alignment {
namespace {

Pose makePose(double yaw, double pitch, const Eigen::Vector3d& t) {
  Pose p = Pose::Identity();
  p.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()))
                   .toRotationMatrix();
  p.translation() = t;
  return p;
}

// Static world points observed from a sensor pose: the scan a LiDAR at `pose` would record.
PointCloud observe(const std::vector<Eigen::Vector3d>& world, const Pose& pose) {
  PointCloud cloud;
  const Pose inv = pose.inverse();
  for (const auto& w : world) {
    const Eigen::Vector3d s = inv * w;
    cloud.push_back(static_cast<float>(s.x()), static_cast<float>(s.y()), static_cast<float>(s.z()), 0.25f);
  }
  return cloud;
}

std::vector<Eigen::Vector3d> staticScene(const Eigen::Vector3d& around, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-30.0, 30.0);
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < 500; ++i) pts.push_back(around + Eigen::Vector3d(u(rng), u(rng), 0.1 * u(rng)));
  return pts;
}

double maxDistance(const AlignedScan& a, const AlignedScan& b) {
  double d = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) d = std::max(d, static_cast<double>((a.world_points.xyz(i) - b.world_points.xyz(i)).norm()));
  return d;
}

TEST(AlignerTest, StaticPointsSeenFromTwoPosesCoincide) {
  const auto world = staticScene({5, 2, 0}, 1);
  const Pose a = makePose(0.1, 0.01, {0, 0, 1.7});
  const Pose b = makePose(0.6, -0.02, {8, 3, 1.9});
  Aligner aligner;
  const auto sa = aligner.align({"00", 0}, observe(world, a), a, 0.0);
  const auto sb = aligner.align({"00", 1}, observe(world, b), b, 0.1);
  EXPECT_LT(maxDistance(sa, sb), 1e-4);
  // Without alignment the same points are metres apart.
  double raw = 0.0;
  const auto ca = observe(world, a), cb = observe(world, b);
  for (std::size_t i = 0; i < ca.size(); ++i) raw = std::max(raw, static_cast<double>((ca.xyz(i) - cb.xyz(i)).norm()));
  EXPECT_GT(raw, 1.0);
}

TEST(AlignerTest, OutputIsRelativeToTheFirstPoseOfTheSequence) {
  const Pose first = makePose(0.3, 0.0, {1000, -500, 20});
  AlignmentOptions at_the_sensor;  // the point at the sensor itself is what this test looks at
  at_the_sensor.min_range = 0.0;
  Aligner aligner(at_the_sensor);
  PointCloud origin_point;
  origin_point.push_back(0, 0, 0, 1.0f);
  const auto s = aligner.align({"00", 0}, origin_point, first, 0.0);
  EXPECT_NEAR(s.world_points.xyz(0).norm(), 0.0, 1e-6);
  EXPECT_TRUE(aligner.origin().isApprox(first.translation()));
  EXPECT_TRUE(s.pose.isApprox(first));
  EXPECT_NEAR(s.sensorPosition().norm(), 0.0, 1e-12);
  // Remission and point order are kept.
  EXPECT_FLOAT_EQ(s.world_points.remission(0), 1.0f);
}

TEST(AlignerTest, StaysFloatPreciseTenKilometresFromTheStartInUtmLikeCoordinates) {
  // Absolute world coordinates like UTM (hundreds of km) where float32 alone has 6 cm steps.
  const Eigen::Vector3d start(4.5e5, 5.4e6, 200.0);
  const Eigen::Vector3d far = start + Eigen::Vector3d(7071.0, 7071.0, 3.0);  // 10 km driven
  const auto world = staticScene(far, 3);
  const Pose a = makePose(0.2, 0.0, far + Eigen::Vector3d(-4, 1, 1.7));
  const Pose b = makePose(0.25, 0.01, far + Eigen::Vector3d(3, 2, 1.7));
  Aligner aligner;
  aligner.align({"05", 0}, PointCloud(), makePose(0, 0, start), 0.0);
  const auto sa = aligner.align({"05", 1}, observe(world, a), a, 1.0);
  const auto sb = aligner.align({"05", 2}, observe(world, b), b, 1.1);
  // Float32 near 1e4 m has a 1 mm step: the two views agree to that, and to the truth.
  EXPECT_LT(maxDistance(sa, sb), 2e-3);
  for (std::size_t i = 0; i < world.size(); ++i) {
    const Eigen::Vector3d truth = world[i] - start;
    EXPECT_LT((sa.world_points.xyz(i).cast<double>() - truth).norm(), 2e-3);
  }
  // Naive float32 world coordinates are far worse there.
  double naive = 0.0;
  const PointCloud ca = observe(world, a);
  for (std::size_t i = 0; i < world.size(); ++i) {
    const Eigen::Vector3f w = a.cast<float>() * ca.xyz(i);
    naive = std::max(naive, (w.cast<double>() - world[i]).norm());
  }
  EXPECT_GT(naive, 0.05);
}

TEST(AlignerTest, NewSequenceStartsANewOrigin) {
  Aligner aligner;
  aligner.align({"00", 0}, PointCloud(), makePose(0, 0, {10, 0, 0}), 0.0);
  aligner.align({"01", 0}, PointCloud(), makePose(0, 0, {-50, 5, 0}), 0.0);
  EXPECT_TRUE(aligner.origin().isApprox(Eigen::Vector3d(-50, 5, 0)));
  aligner.reset();
  EXPECT_FALSE(aligner.hasOrigin());
  EXPECT_THROW(aligner.origin(), Error);
}

TEST(AlignerTest, BadPoseThrowsNamingTheFrame) {
  Aligner aligner;
  Pose bad = makePose(0.1, 0, {0, 0, 0});
  bad.linear() *= 1.1;
  try {
    aligner.align({"07", 42}, PointCloud(), bad, 0.0);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kFormat);
    EXPECT_NE(e.where().find("frame 42"), std::string::npos) << e.where();
  }
  EXPECT_FALSE(aligner.hasOrigin());  // a rejected pose must not fix the origin
}

TEST(AlignerTest, MissingPoseThrows) {
  Aligner aligner;
  EXPECT_THROW(aligner.align({"07", 3}, PointCloud(), std::optional<Pose>{}, 0.0), Error);
  const PoseTable table(std::vector<Pose>(2, Pose::Identity()), "poses.txt", 1e-4);
  EXPECT_THROW(aligner.align({"07", 5}, PointCloud(), table, 0.0), Error);
  EXPECT_NO_THROW(aligner.align({"07", 1}, PointCloud(), table, 0.0));
}

// Points outside the validity range get no position (NaN) and are counted; the others are
// moved as before, so no absurd coordinate is ever transformed or cast.
TEST(AlignerTest, PointsOutsideTheValidityRangeAreDroppedAndCounted) {
  AlignmentOptions options;
  options.min_range = 0.9;
  options.max_range = 120.0;
  Aligner aligner(options);
  PointCloud cloud;
  cloud.push_back(10.0f, 0.0f, -1.0f, 0.3f);   // valid
  cloud.push_back(1e30f, 0.0f, 0.0f, 0.3f);    // absurd
  cloud.push_back(1e10f, 2.0f, 0.0f, 0.3f);    // absurd
  cloud.push_back(0.0f, 500.0f, 0.0f, 0.3f);   // beyond the sensor's range
  cloud.push_back(0.0f, 0.0f, 0.0f, 0.3f);     // a zeroed point
  cloud.push_back(0.0f, 119.0f, 10.0f, 0.3f);  // just inside
  const Pose pose = makePose(0.3, 0.0, {100.0, 50.0, 2.0});
  const AlignedScan a = aligner.align({"07", 0}, cloud, pose, 0.0);
  ASSERT_EQ(a.size(), 6u);
  EXPECT_EQ(a.invalid_points, 4u);
  const std::vector<bool> expected = {true, false, false, false, false, true};
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a.valid(i), expected[i]) << "point " << i;
  }
  const Eigen::Vector3d w = pose * Eigen::Vector3d(10.0, 0.0, -1.0) - aligner.origin();
  EXPECT_NEAR((a.world_points.xyz(0).cast<double>() - w).norm(), 0.0, 1e-4);

  // The same points left in the sensor frame (the public output): the same ones dropped, the
  // others exactly as given, remission kept for all.
  std::size_t invalid = 0;
  const PointCloud kept = keepValidityRange(cloud, options, invalid);
  ASSERT_EQ(kept.size(), 6u);
  EXPECT_EQ(invalid, 4u);
  for (std::size_t i = 0; i < kept.size(); ++i) {
    EXPECT_EQ(kept.remission(i), 0.3f) << "point " << i;
    if (expected[i]) {
      EXPECT_EQ(kept.xyz(i), cloud.xyz(i)) << "point " << i;
    } else {
      EXPECT_TRUE(std::isnan(kept.xyz(i).x()) && std::isnan(kept.xyz(i).y()) && std::isnan(kept.xyz(i).z()))
          << "point " << i;
    }
  }
}

}  // namespace
}  // namespace pls4d::alignment
