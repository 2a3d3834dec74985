#include "pls4d/clustering/clusterer.hpp"

#include <map>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "pls4d/clustering/oracle_outputs.hpp"
#include "pls4d/core/error.hpp"
#include "scene.hpp"

namespace pls4d::clustering {
namespace {

// Purity: share of each predicted instance's points on its majority ground-truth instance;
// recall: share of each ground-truth instance's points in its best predicted instance.
struct Quality {
  double min_purity = 1.0, min_recall = 1.0;
  std::size_t predicted = 0;
};

Quality measure(const std::vector<std::uint32_t>& gt, const std::vector<std::uint32_t>& pred) {
  std::map<std::uint32_t, std::map<std::uint32_t, std::size_t>> by_pred, by_gt;
  for (std::size_t i = 0; i < gt.size(); ++i) {
    if (pred[i]) ++by_pred[pred[i]][gt[i]];
    if (gt[i]) ++by_gt[gt[i]][pred[i]];
  }
  Quality q;
  q.predicted = by_pred.size();
  auto best_share = [](const std::map<std::uint32_t, std::size_t>& m, bool skip_zero) {
    std::size_t best = 0, total = 0;
    for (const auto& [k, n] : m) {
      total += n;
      if (!(skip_zero && k == 0)) best = std::max(best, n);
    }
    return static_cast<double>(best) / static_cast<double>(total);
  };
  for (const auto& kv : by_pred) q.min_purity = std::min(q.min_purity, best_share(kv.second, false));
  for (const auto& kv : by_gt) q.min_recall = std::min(q.min_recall, best_share(kv.second, true));
  return q;
}

// Hand-made volume: explicit per-point values, 1-d embedding, constant variances.
struct Tiny {
  std::vector<float> xyz, time, embedding, variance, objectness;
  std::vector<std::uint8_t> semantic;
  void add(float x, float e, float obj, std::uint8_t cls = 1) {
    xyz.insert(xyz.end(), {x, 0.0f, 0.0f});
    time.push_back(0.0f);
    embedding.push_back(e);
    variance.insert(variance.end(), {1.0f, 1.0f, 1.0f, 1.0f, 1.0f});
    objectness.push_back(obj);
    semantic.push_back(cls);
  }
  ClusterInput input() const {
    ClusterInput in;
    in.num_points = time.size();
    in.xyz = xyz.data();
    in.time = time.data();
    in.embedding = embedding.data();
    in.embedding_dim = 1;
    in.variance = variance.data();
    in.objectness = objectness.data();
    in.semantic = semantic.data();
    return in;
  }
};

ClusteringOptions embeddingOnly() {
  ClusteringOptions o;
  o.use_xyz = false;
  o.use_time = false;
  return o;
}

}  // namespace

TEST(ClustererTest, RecoversOracleInstancesWithHighPurityAndRecall) {
  const auto scene = test::makeScene(30, 300, 5000, 4, 7);
  OracleOptions oo;
  oo.seed = 11;
  const auto out = makeOracleOutputs(scene.xyz.data(), scene.size(), scene.gt.data(), oo);
  const auto in = oracleInput(out, scene.xyz.data(), scene.time.data(), scene.semantic.data(), scene.size());
  for (const bool emb : {true, false}) {
    auto o = ClusteringOptions{};
    o.use_embedding = emb;  // xyzt alone also separates boxes 8 m apart
    const auto result = Clusterer(o).cluster(in);
    const auto q = measure(scene.gt, result.instance);
    EXPECT_EQ(q.predicted, 30u) << "use_embedding " << emb;
    EXPECT_GT(q.min_purity, 0.99) << "use_embedding " << emb;
    EXPECT_GT(q.min_recall, 0.95) << "use_embedding " << emb;
  }
}

TEST(ClustererTest, ReportsSizeMajorityClassAndMeanObjectnessPerInstance) {
  const auto scene = test::makeScene(5, 200, 500, 2, 3);
  auto semantic = scene.semantic;
  for (std::size_t i = 0; i < semantic.size(); i += 10)
    if (semantic[i] == 1) semantic[i] = 6;  // a few person votes inside each car
  const auto out = makeOracleOutputs(scene.xyz.data(), scene.size(), scene.gt.data(), OracleOptions{});
  const auto result = Clusterer(ClusteringOptions{}).cluster(oracleInput(out, scene.xyz.data(), scene.time.data(), semantic.data(), scene.size()));
  ASSERT_FALSE(result.instances.empty());
  for (std::size_t k = 0; k < result.instances.size(); ++k) {
    const auto& inst = result.instances[k];
    EXPECT_EQ(inst.id, k + 1);
    std::size_t size = 0;
    double obj = 0.0;
    std::map<int, std::size_t> votes;
    for (std::size_t i = 0; i < scene.size(); ++i) {
      if (result.instance[i] != inst.id) continue;
      ++size;
      obj += out.objectness[i];
      ++votes[semantic[i]];
    }
    EXPECT_EQ(inst.size, size);
    EXPECT_NEAR(inst.mean_objectness, obj / static_cast<double>(size), 1e-4);
    EXPECT_EQ(inst.majority_class, 1);
    EXPECT_GT(votes[6], 0u);
    EXPECT_EQ(result.instance[inst.seed], inst.id);
    EXPECT_GE(out.objectness[inst.seed], 0.7f);
  }
}

TEST(ClustererTest, NeverClustersStuffPoints) {
  Tiny t;
  t.add(0.0f, 0.0f, 1.0f, 9);  // road with high objectness: not a candidate
  t.add(0.1f, 0.0f, 0.9f, 9);
  const auto r = Clusterer(ClusteringOptions{}).cluster(t.input());
  EXPECT_TRUE(r.instances.empty());
  EXPECT_EQ(r.instance, (std::vector<std::uint32_t>{0, 0}));
}

TEST(ClustererTest, GateExcludesFarPointsEvenWithIdenticalEmbedding) {
  Tiny t;
  t.add(0.0f, 0.0f, 1.0f);
  t.add(1.0f, 0.0f, 0.1f);
  t.add(5.0f, 0.0f, 0.1f);  // beyond 4.47 m, same embedding
  auto o = embeddingOnly();
  auto r = Clusterer(o).cluster(t.input());
  EXPECT_EQ(r.instance, (std::vector<std::uint32_t>{1, 1, 0}));
  o.gate_radius_m = 6.0f;
  r = Clusterer(o).cluster(t.input());
  EXPECT_EQ(r.instance, (std::vector<std::uint32_t>{1, 1, 1}));
}

TEST(ClustererTest, StopsSeedingBelowTheObjectnessThreshold) {
  Tiny t;
  t.add(0.0f, 0.0f, 0.69f);
  t.add(0.5f, 0.0f, 0.2f);
  auto o = embeddingOnly();
  EXPECT_TRUE(Clusterer(o).cluster(t.input()).instances.empty());
  o.seed_min_objectness = 0.6f;
  EXPECT_EQ(Clusterer(o).cluster(t.input()).instances.size(), 1u);
}

TEST(ClustererTest, MembersLeaveThePoolSoTheFirstSeedKeepsSharedPoints) {
  Tiny t;
  t.add(0.0f, 0.0f, 1.0f);   // seed A, embedding 0
  t.add(0.5f, 0.8f, 0.1f);   // p under A: exp(-0.32) = 0.73; under B: exp(-0.18) = 0.84
  t.add(1.0f, 1.4f, 0.9f);   // seed B, p under A: exp(-0.98) = 0.38 (stays in the pool)
  const auto r = Clusterer(embeddingOnly()).cluster(t.input());
  ASSERT_EQ(r.instances.size(), 1u);  // B alone is below min_cluster_size 2
  EXPECT_EQ(r.instance, (std::vector<std::uint32_t>{1, 1, 0}));
  auto o = embeddingOnly();
  o.min_cluster_size = 1;
  EXPECT_EQ(Clusterer(o).cluster(t.input()).instance, (std::vector<std::uint32_t>{1, 1, 2}));
}

TEST(ClustererTest, UndersizedClusterReturnsItsMembersToThePool) {
  Tiny t;
  t.add(0.0f, 0.0f, 1.0f);  // seed with one member: dropped at min size 3
  t.add(0.3f, 0.6f, 0.5f);
  t.add(0.6f, 1.4f, 0.9f);  // next seed: claims the point the first seed had to give back
  t.add(0.9f, 2.0f, 0.1f);
  auto o = embeddingOnly();
  o.min_cluster_size = 3;
  const auto r = Clusterer(o).cluster(t.input());
  EXPECT_EQ(r.instance, (std::vector<std::uint32_t>{0, 1, 1, 1}));
}

TEST(ClustererTest, ReferenceMembershipClustersOracleScene) {
  const auto scene = test::makeScene(10, 200, 1000, 4, 5);
  OracleOptions oo;
  oo.embedding_variance = 1.0f;  // the reference sum divides by the variance sum: keep it ~ number of dims
  oo.xyz_variance = 1.0f;
  oo.time_variance = 1.0f;
  const auto out = makeOracleOutputs(scene.xyz.data(), scene.size(), scene.gt.data(), oo);
  auto o = ClusteringOptions{};
  o.membership = Membership::kReferenceSum;
  o.use_xyz = false;
  o.use_time = false;
  const auto r = Clusterer(o).cluster(oracleInput(out, scene.xyz.data(), scene.time.data(), scene.semantic.data(), scene.size()));
  const auto q = measure(scene.gt, r.instance);
  EXPECT_EQ(q.predicted, 10u);
  EXPECT_GT(q.min_purity, 0.99);
}

TEST(ClustererTest, RejectsInvalidOptionsAndMissingInputs) {
  ClusteringOptions o;
  o.gate_radius_m = 0.0f;
  EXPECT_THROW(Clusterer{o}, Error);
  Tiny t;
  t.add(0.0f, 0.0f, 1.0f);
  auto in = t.input();
  in.semantic = nullptr;
  try {
    Clusterer(ClusteringOptions{}).cluster(in);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kInvalidArgument);
    EXPECT_NE(std::string(e.what()).find("semantic"), std::string::npos);
  }
  EXPECT_TRUE(Clusterer(ClusteringOptions{}).cluster(ClusterInput{}).instance.empty());
}

}  // namespace pls4d::clustering

namespace pls4d::clustering {

TEST(ClustererTest, BadSeedVarianceErrorNamesTheVolumeIndex) {
  Tiny t;
  t.add(5.0f, 0.0f, 1.0f, 9);  // stuff: not a candidate, so candidate and volume indices differ
  t.add(0.0f, 0.0f, 1.0f);
  t.add(0.1f, 0.0f, 0.2f);
  t.variance[5 * 1 + 0] = -1.0f;  // seed (volume point 1), embedding variance
  try {
    Clusterer(ClusteringOptions{}).cluster(t.input());
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kInvalidArgument);
    EXPECT_NE(std::string(e.what()).find("variance[1][0]"), std::string::npos) << e.what();
  }
}

// With seeds_from_current_scan a past point, however high its objectness, seeds nothing: an
// object seen only in a past scan gets no instance, and a current object's cluster still takes
// in its past points.
TEST(ClustererTest, SeedsFromTheCurrentScanOnly) {
  Tiny t;
  t.add(0.0f, 0.0f, 0.9f);  // current object, its current point
  t.add(0.1f, 0.0f, 0.5f);
  t.add(0.2f, 0.0f, 0.99f);  // the same object in a past scan
  t.time[2] = 1.0f;
  t.add(0.0f, 5.0f, 0.95f);  // an object only in past scans
  t.add(0.1f, 5.0f, 0.95f);
  t.time[3] = t.time[4] = 2.0f;
  ClusteringOptions o = embeddingOnly();
  o.seed_min_objectness = 0.4f;
  const auto any = Clusterer(o).cluster(t.input());
  EXPECT_NE(any.instance[3], 0u);  // seeded from the past
  EXPECT_EQ(any.instances.size(), 2u);
  o.seeds_from_current_scan = true;
  const auto current = Clusterer(o).cluster(t.input());
  ASSERT_EQ(current.instances.size(), 1u);
  EXPECT_EQ(current.instances[0].seed, 0u);  // the best current point, not the better past one
  EXPECT_EQ(current.instance[0], current.instance[2]);  // its past point joined
  EXPECT_EQ(current.instance[3], 0u);
  EXPECT_EQ(current.instance[4], 0u);
  // The option needs the points' scans.
  auto in = t.input();
  in.time = nullptr;
  EXPECT_THROW(Clusterer(o).cluster(in), Error);
}

}  // namespace pls4d::clustering
