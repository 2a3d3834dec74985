#include "pls4d/clustering/membership.hpp"

#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "pls4d/core/error.hpp"

namespace pls4d::clustering {
namespace {

// Two points with a 2-d embedding, worked by hand: the seed (point 0) sits at the origin of
// every dim; point 1 is off by e = (1, 2), xyz = (1, 0, 0), t = 1. Seed variances: e (1, 4),
// xyz (2, 2, 2), t 1, so the squared terms are e: 1 and 1, xyz: 0.5, 0, 0, t: 1.
struct Pair {
  std::vector<float> xyz{0, 0, 0, 1, 0, 0};
  std::vector<float> time{0, 1};
  std::vector<float> embedding{0, 0, 1, 2};
  std::vector<float> variance{1, 4, 2, 2, 2, 1, /*point 1, unused as seed*/ 1, 1, 1, 1, 1, 1};
  std::vector<float> objectness{1.0f, 0.9f};
  std::vector<std::uint8_t> semantic{1, 1};
  ClusterInput input() const {
    ClusterInput in;
    in.num_points = 2;
    in.xyz = xyz.data();
    in.time = time.data();
    in.embedding = embedding.data();
    in.embedding_dim = 2;
    in.variance = variance.data();
    in.objectness = objectness.data();
    in.semantic = semantic.data();
    return in;
  }
};

ClusteringOptions parts(Membership m, bool emb, bool xyz, bool t) {
  ClusteringOptions o;
  o.membership = m;
  o.use_embedding = emb;
  o.use_xyz = xyz;
  o.use_time = t;
  o.variance_epsilon = 0.0f;
  return o;
}

}  // namespace

TEST(MembershipTest, GaussianIsUnnormalisedExpOfHalfMahalanobisForEachAblation) {
  const Pair p;
  const auto in = p.input();
  using M = Membership;
  EXPECT_NEAR(membership(in, parts(M::kGaussian, true, false, false), 0, 1), std::exp(-0.5 * (1.0 + 1.0)), 1e-6);
  EXPECT_NEAR(membership(in, parts(M::kGaussian, false, true, false), 0, 1), std::exp(-0.5 * 0.5), 1e-6);
  EXPECT_NEAR(membership(in, parts(M::kGaussian, false, true, true), 0, 1), std::exp(-0.5 * (0.5 + 1.0)), 1e-6);
  EXPECT_NEAR(membership(in, parts(M::kGaussian, true, true, true), 0, 1), std::exp(-0.5 * (2.0 + 0.5 + 1.0)), 1e-6);
}

TEST(MembershipTest, ReferenceSumAveragesPerDimTermsOverVarianceSumForEachAblation) {
  const Pair p;
  const auto in = p.input();
  using M = Membership;
  const double h = std::exp(-0.5), q = std::exp(-0.25);
  EXPECT_NEAR(membership(in, parts(M::kReferenceSum, true, false, false), 0, 1), (h + h) / (1 + 4), 1e-6);
  EXPECT_NEAR(membership(in, parts(M::kReferenceSum, false, true, false), 0, 1), (q + 1 + 1) / (2 + 2 + 2), 1e-6);
  EXPECT_NEAR(membership(in, parts(M::kReferenceSum, false, true, true), 0, 1), (q + 1 + 1 + h) / (2 + 2 + 2 + 1), 1e-6);
  EXPECT_NEAR(membership(in, parts(M::kReferenceSum, true, true, true), 0, 1),
              (h + h + q + 1 + 1 + h) / (1 + 4 + 2 + 2 + 2 + 1), 1e-6);
}

TEST(MembershipTest, VarianceEpsilonIsAddedToEveryVariance) {
  const Pair p;
  auto o = parts(Membership::kGaussian, true, false, false);
  o.variance_epsilon = 1.0f;
  EXPECT_NEAR(membership(p.input(), o, 0, 1), std::exp(-0.5 * (1.0 / 2.0 + 4.0 / 5.0)), 1e-6);
}

TEST(MembershipTest, SeedBelongsToItselfWithProbabilityOneUnderGaussian) {
  const Pair p;
  EXPECT_FLOAT_EQ(membership(p.input(), parts(Membership::kGaussian, true, true, true), 0, 0), 1.0f);
}

TEST(MembershipTest, IsMemberAgreesWithProbabilityAtTheThreshold) {
  const Pair p;
  const auto in = p.input();
  for (const auto m : {Membership::kGaussian, Membership::kReferenceSum}) {
    auto o = parts(m, true, true, true);
    const float prob = membership(in, o, 0, 1);
    o.membership_threshold = prob * 0.999f;
    EXPECT_TRUE(SeedGaussian(in, o, 0).isMember(1)) << toString(m);
    o.membership_threshold = prob * 1.001f;
    EXPECT_FALSE(SeedGaussian(in, o, 0).isMember(1)) << toString(m);
  }
}

TEST(MembershipTest, RejectsNegativeOrNonFiniteSeedVariance) {
  Pair p;
  p.variance[3] = -1.0f;  // y variance of the seed
  try {
    membership(p.input(), parts(Membership::kGaussian, true, true, true), 0, 1);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kInvalidArgument);
    EXPECT_NE(std::string(e.what()).find("variance[0][3]"), std::string::npos) << e.what();
  }
  p.variance[3] = std::nanf("");
  EXPECT_THROW(membership(p.input(), parts(Membership::kGaussian, true, true, true), 0, 1), Error);
}

TEST(MembershipTest, RejectsZeroVarianceWithoutEpsilon) {
  Pair p;
  p.variance[0] = 0.0f;
  EXPECT_THROW(membership(p.input(), parts(Membership::kGaussian, true, false, false), 0, 1), Error);
  auto o = parts(Membership::kGaussian, true, false, false);
  o.variance_epsilon = 1e-5f;
  EXPECT_LT(membership(p.input(), o, 0, 1), 1e-6f);  // a tiny variance: the point is far out
}

TEST(MembershipTest, RejectsMissingFieldsNamingThem) {
  Pair p;
  auto in = p.input();
  in.embedding = nullptr;
  try {
    membership(in, parts(Membership::kGaussian, true, true, true), 0, 1);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("ClusterInput.embedding"), std::string::npos) << e.what();
  }
  // Not needed when the embedding is not used.
  EXPECT_NO_THROW(membership(in, parts(Membership::kGaussian, false, true, true), 0, 1));
  in = p.input();
  in.embedding_dim = 0;
  EXPECT_THROW(membership(in, parts(Membership::kGaussian, true, false, false), 0, 1), Error);
  in = p.input();
  in.time = nullptr;
  EXPECT_THROW(membership(in, parts(Membership::kGaussian, false, true, true), 0, 1), Error);
  EXPECT_THROW(membership(p.input(), parts(Membership::kGaussian, true, true, true), 0, 5), Error);
}

}  // namespace pls4d::clustering
