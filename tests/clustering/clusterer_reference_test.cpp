// Pins the optimised clusterer (kd-tree gate, early-exit membership, sorted seed keys) to a
// straightforward reference written here: brute force over all candidates, double arithmetic,
// p = exp(-1/2 Mahalanobis^2) or the reference sum compared with the threshold directly.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "pls4d/clustering/clusterer.hpp"
#include "pls4d/clustering/oracle_outputs.hpp"
#include "scene.hpp"

namespace pls4d::clustering {
namespace {

bool isThing(std::uint8_t c) { return c >= 1 && c <= 8; }

double referenceProbability(const ClusterInput& in, const ClusteringOptions& o, std::size_t s, std::size_t j) {
  const std::size_t d = in.embedding_dim, stride = in.varianceStride();
  const float* s2 = in.variance + s * stride;
  double mahalanobis = 0.0, exp_sum = 0.0, var_sum = 0.0;
  auto add = [&](double diff, float variance) {
    const double v = static_cast<double>(variance + o.variance_epsilon);
    mahalanobis += diff * diff / v;
    exp_sum += std::exp(-0.5 * diff * diff / v);
    var_sum += v;
  };
  if (o.use_embedding)
    for (std::size_t k = 0; k < d; ++k) add(double(in.embedding[j * d + k]) - double(in.embedding[s * d + k]), s2[k]);
  if (o.use_xyz)
    for (std::size_t k = 0; k < 3; ++k) add(double(in.xyz[3 * j + k]) - double(in.xyz[3 * s + k]), s2[d + k]);
  if (o.use_time) add(double(in.time[j]) - double(in.time[s]), s2[d + 3]);
  return o.membership == Membership::kGaussian ? std::exp(-0.5 * mahalanobis) : exp_sum / var_sum;
}

// The gate as nanoflann's L2_Simple_Adaptor evaluates it: float squared distance, strictly less.
bool inGate(const ClusterInput& in, const ClusteringOptions& o, std::size_t s, std::size_t j) {
  float dist2 = 0.0f;
  for (std::size_t k = 0; k < 3; ++k) {
    const float diff = in.xyz[3 * s + k] - in.xyz[3 * j + k];
    dist2 += diff * diff;
  }
  return dist2 < o.gate_radius_m * o.gate_radius_m;
}

ClusterResult referenceCluster(const ClusterInput& in, const ClusteringOptions& o) {
  ClusterResult r;
  r.instance.assign(in.num_points, 0);
  std::vector<char> pool(in.num_points, 0);
  std::vector<std::size_t> seeds;
  for (std::size_t i = 0; i < in.num_points; ++i) {
    pool[i] = isThing(in.semantic[i]);
    if (pool[i] && in.objectness[i] >= o.seed_min_objectness) seeds.push_back(i);
  }
  std::stable_sort(seeds.begin(), seeds.end(), [&](std::size_t a, std::size_t b) { return in.objectness[a] > in.objectness[b]; });
  for (const std::size_t s : seeds) {
    if (!pool[s]) continue;
    pool[s] = 0;
    ++r.seeds_tried;
    std::vector<std::size_t> members{s};
    for (std::size_t j = 0; j < in.num_points; ++j) {
      if (!isThing(in.semantic[j]) || !inGate(in, o, s, j)) continue;
      ++r.evaluations;
      if (pool[j] && referenceProbability(in, o, s, j) >= o.membership_threshold) members.push_back(j);
    }
    if (static_cast<int>(members.size()) < o.min_cluster_size) continue;
    Instance inst;
    inst.id = static_cast<std::uint32_t>(r.instances.size() + 1);
    inst.size = members.size();
    inst.seed = s;
    std::vector<std::size_t> votes(256, 0);
    double objectness = 0.0;
    for (const std::size_t j : members) {
      pool[j] = 0;
      r.instance[j] = inst.id;
      ++votes[in.semantic[j]];
      objectness += in.objectness[j];
    }
    inst.majority_class = static_cast<int>(std::max_element(votes.begin(), votes.end()) - votes.begin());
    inst.mean_objectness = static_cast<float>(objectness / static_cast<double>(members.size()));
    r.instances.push_back(inst);
  }
  return r;
}

void expectSame(const ClusterResult& got, const ClusterResult& want, const std::string& what) {
  EXPECT_EQ(got.instance, want.instance) << what;
  EXPECT_EQ(got.seeds_tried, want.seeds_tried) << what;
  EXPECT_EQ(got.evaluations, want.evaluations) << what;
  ASSERT_EQ(got.instances.size(), want.instances.size()) << what;
  for (std::size_t k = 0; k < got.instances.size(); ++k) {
    EXPECT_EQ(got.instances[k].id, want.instances[k].id) << what;
    EXPECT_EQ(got.instances[k].size, want.instances[k].size) << what;
    EXPECT_EQ(got.instances[k].seed, want.instances[k].seed) << what;
    EXPECT_EQ(got.instances[k].majority_class, want.instances[k].majority_class) << what;
    EXPECT_FLOAT_EQ(got.instances[k].mean_objectness, want.instances[k].mean_objectness) << what;
  }
}

// A crowded seeded scene: noisy oracle outputs (many points near the threshold, competing seeds,
// undersized clusters), mixed thing classes, per-point variances, repeated objectness values.
struct Crowded {
  test::Scene scene;
  OracleOutputs out;
  std::vector<std::uint8_t> semantic;
  Crowded(std::size_t dim, float noise, std::uint32_t seed) : scene(test::makeScene(24, 150, 3000, 4, seed)) {
    OracleOptions oo;
    oo.embedding_dim = dim;
    oo.embedding_noise = noise;
    oo.code_scale = 1.0f;
    oo.xyz_variance = 4.0f;
    oo.seed = seed;
    out = makeOracleOutputs(scene.xyz.data(), scene.size(), scene.gt.data(), oo);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(0.5f, 2.0f);
    for (auto& v : out.variance) v *= u(rng);
    for (std::size_t i = 0; i < scene.size(); i += 7) out.objectness[i] = 0.8f;  // ties in the seed order
    semantic = scene.semantic;
    for (std::size_t i = 0; i < semantic.size(); i += 5)
      if (semantic[i] == 1) semantic[i] = static_cast<std::uint8_t>(1 + i % 8);
  }
  float referenceThreshold(const ClusteringOptions& o) const {
    const std::size_t d = out.embedding_dim, stride = d + 4;
    double dims = 0.0, sum = 0.0;
    for (std::size_t k = 0; k < stride; ++k) {
      const bool on = k < d ? o.use_embedding : k < d + 3 ? o.use_xyz : o.use_time;
      if (!on) continue;
      dims += 1.0;
      for (std::size_t i = 0; i < scene.size(); ++i) sum += out.variance[i * stride + k];
    }
    return static_cast<float>(std::min(0.9, 0.8 * dims / (sum / static_cast<double>(scene.size()))));
  }
  ClusterInput input() const { return oracleInput(out, scene.xyz.data(), scene.time.data(), semantic.data(), scene.size()); }
};

}  // namespace

TEST(ClustererReferenceTest, MatchesBruteForceReferenceExactlyForEveryVariant) {
  std::size_t instances = 0;
  for (const std::size_t dim : {3u, 32u, 70u}) {
    const Crowded c(dim, 0.5f, static_cast<std::uint32_t>(100 + dim));
    const auto in = c.input();
    for (const auto membership : {Membership::kGaussian, Membership::kReferenceSum}) {
      for (int variant = 0; variant < 4; ++variant) {
        ClusteringOptions o;
        o.membership = membership;
        o.use_embedding = variant != 1;
        o.use_time = variant != 2;
        o.min_cluster_size = variant == 3 ? 8 : 2;
        // The reference sum is at most (active dims) / (variance sum): put the threshold where
        // it splits the candidates.
        if (membership == Membership::kReferenceSum) o.membership_threshold = c.referenceThreshold(o);
        const std::string what = "dim " + std::to_string(dim) + " " + toString(membership) + " variant " + std::to_string(variant);
        const auto want = referenceCluster(in, o);
        ASSERT_GT(want.seeds_tried, 10u) << what;  // the scene must exercise the loop
        instances += want.instances.size();
        expectSame(Clusterer(o).cluster(in), want, what);
      }
    }
  }
  EXPECT_GT(instances, 1000u);
}

}  // namespace pls4d::clustering
