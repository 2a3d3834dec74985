#include "pls4d/synth/primitive.hpp"

#include <gtest/gtest.h>

#include "pls4d/synth/random.hpp"
#include "pls4d/synth/ray_grid.hpp"

namespace pls4d::synth {
namespace {

Primitive make(Primitive::Shape shape, Eigen::Vector3f c, Eigen::Vector3f half, float yaw = 0.0f) {
  Primitive p;
  p.shape = shape;
  p.center = c;
  p.half = half;
  p.yaw = yaw;
  return p;
}

TEST(PrimitiveTest, RayHitsTheNearFaceOfABoxAtItsDistance) {
  const auto box = make(Primitive::Shape::kBox, {10, 0, 1}, {2, 1, 1});
  EXPECT_NEAR(intersect(box, {0, 0, 1}, {1, 0, 0}, 100), 8.0f, 1e-5f);
  EXPECT_EQ(intersect(box, {0, 0, 1}, {1, 0, 0}, 7.9f), kNoHit);  // beyond t_max
  EXPECT_EQ(intersect(box, {0, 0, 1}, {0, 1, 0}, 100), kNoHit);
}

TEST(PrimitiveTest, RotatedBoxIsHitWhereItsCornerPointsAtTheRay) {
  const float yaw = 0.78539816f;  // 45 deg: the corner at distance sqrt(2) from the centre faces the ray
  const auto box = make(Primitive::Shape::kBox, {10, 0, 0}, {1, 1, 1}, yaw);
  EXPECT_NEAR(intersect(box, {0, 0, 0}, {1, 0, 0}, 100), 10.0f - std::sqrt(2.0f), 1e-4f);
}

TEST(PrimitiveTest, CylinderSideAndCapAreHit) {
  const auto cyl = make(Primitive::Shape::kCylinder, {5, 0, 2}, {0.5f, 0.5f, 2});
  EXPECT_NEAR(intersect(cyl, {0, 0, 2}, {1, 0, 0}, 100), 4.5f, 1e-5f);
  EXPECT_NEAR(intersect(cyl, {5, 0, 10}, {0, 0, -1}, 100), 6.0f, 1e-5f);  // top cap at z = 4
  EXPECT_EQ(intersect(cyl, {0, 0, 5}, {1, 0, 0}, 100), kNoHit);         // above it
}

TEST(PrimitiveTest, EllipsoidIsHitOnItsSemiAxis) {
  const auto e = make(Primitive::Shape::kEllipsoid, {0, 10, 1}, {1, 2, 0.5f});
  EXPECT_NEAR(intersect(e, {0, 0, 1}, {0, 1, 0}, 100), 8.0f, 1e-4f);
  EXPECT_NEAR(intersect(e, {0, 10, 5}, {0, 0, -1}, 100), 3.5f, 1e-4f);
}

TEST(PrimitiveTest, HitPointsLieOnTheSurface) {
  Rng rng(3);
  for (auto shape : {Primitive::Shape::kBox, Primitive::Shape::kCylinder, Primitive::Shape::kEllipsoid}) {
    const auto p = make(shape, {6, 2, 1}, {1.5f, 0.7f, 1.0f}, 0.4f);
    int hits = 0;
    for (int i = 0; i < 500; ++i) {
      const Eigen::Vector3f d = Eigen::Vector3f(6, 2, 0).normalized() +
                                Eigen::Vector3f(0, static_cast<float>(rng.uniform(-0.3, 0.3)),
                                                static_cast<float>(rng.uniform(-0.3, 0.3)));
      const Eigen::Vector3f dir = d.normalized();
      const float t = intersect(p, {0, 0, 1}, dir, 100);
      if (t == kNoHit) continue;
      ++hits;
      EXPECT_NEAR(surfaceDistance(p, Eigen::Vector3f(0, 0, 1) + t * dir), 0.0f, 2e-3f);
    }
    EXPECT_GT(hits, 50);
  }
}

TEST(RayGridTest, FindsTheSameFirstHitAsTestingEveryPrimitive) {
  Rng rng(11);
  std::vector<Primitive> prims;
  for (int i = 0; i < 400; ++i) {
    const auto shape = static_cast<Primitive::Shape>(i % 3);
    prims.push_back(make(shape,
                         {static_cast<float>(rng.uniform(-60, 60)), static_cast<float>(rng.uniform(-60, 60)),
                          static_cast<float>(rng.uniform(0, 4))},
                         {static_cast<float>(rng.uniform(0.1, 4)), static_cast<float>(rng.uniform(0.1, 4)),
                          static_cast<float>(rng.uniform(0.2, 3))},
                         static_cast<float>(rng.uniform(0, 3))));
  }
  RayGrid grid;
  const Eigen::Vector3f o(1.3f, -0.7f, 1.73f);
  grid.build(prims, o.head<2>(), 81.0f, 1.0f);
  int hits = 0;
  for (int i = 0; i < 3000; ++i) {
    const double az = rng.uniform(-3.14159, 3.14159), el = rng.uniform(-0.4, 0.05);
    const Eigen::Vector3f d(static_cast<float>(std::cos(el) * std::cos(az)),
                            static_cast<float>(std::cos(el) * std::sin(az)), static_cast<float>(std::sin(el)));
    float tg, tb;
    const int g = grid.cast(o, d, 80.0f, tg);
    const int b = castBruteForce(prims, o, d, 80.0f, tb);
    ASSERT_EQ(g, b) << "ray " << i;
    if (g >= 0) {
      ++hits;
      EXPECT_FLOAT_EQ(tg, tb);
    }
  }
  EXPECT_GT(hits, 300);
}

TEST(RngTest, SameSeedSameSequenceOtherSeedOther) {
  Rng a(5), b(5), c(6);
  for (int i = 0; i < 10; ++i) {
    const double x = a.uniform();
    EXPECT_EQ(x, b.uniform());
    EXPECT_NE(x, c.uniform());
  }
}

}  // namespace
}  // namespace pls4d::synth
