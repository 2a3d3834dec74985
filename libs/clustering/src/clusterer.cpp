#include "pls4d/clustering/clusterer.hpp"

#include <algorithm>
#include <array>
#include <memory>
#include <utility>

#include <nanoflann.hpp>

#include "pls4d/clustering/membership.hpp"
#include "pls4d/core/error.hpp"

namespace pls4d::clustering {
namespace {

// Learning classes 1..8 are things (SemanticKITTI); only they are clustered.
bool isThing(std::uint8_t learning) { return learning >= 1 && learning <= 8; }

// nanoflann adaptor over a compact copy of the candidates' xyz (contiguous, cache friendly).
struct CandidateCloud {
  std::vector<float> xyz;
  std::size_t kdtree_get_point_count() const { return xyz.size() / 3; }
  float kdtree_get_pt(std::size_t i, std::size_t dim) const { return xyz[3 * i + dim]; }
  template <class Bbox>
  bool kdtree_get_bbox(Bbox&) const { return false; }
};

using KdTree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, CandidateCloud>, CandidateCloud, 3,
                                                   std::uint32_t>;

// Large leaves: the tree is built once per volume over ~20-30k candidates but queried only once
// per seed (~50-100 times), so a cheaper build outweighs slightly slower queries (measured).
constexpr std::size_t kLeafSize = 64;

}  // namespace

Clusterer::Clusterer(const ClusteringOptions& options) : options_(options) { validate(options_, "ClusteringOptions"); }

ClusterResult Clusterer::cluster(const ClusterInput& in) const {
  validate(in, options_);
  ClusterResult result;
  result.instance.assign(in.num_points, 0);

  // Candidates: predicted thing points of all scans of the volume.
  std::vector<std::uint32_t> cand;  // compact index -> volume index
  cand.reserve(in.num_points / 4);
  for (std::size_t i = 0; i < in.num_points; ++i)
    if (isThing(in.semantic[i])) cand.push_back(static_cast<std::uint32_t>(i));
  if (cand.empty()) return result;

  // Seeds can only be candidates above the stop threshold: sort just those.
  std::vector<std::uint32_t> seeds;  // compact indices
  for (std::uint32_t c = 0; c < cand.size(); ++c)
    if (in.objectness[cand[c]] >= options_.seed_min_objectness) seeds.push_back(c);
  if (seeds.empty()) return result;
  std::stable_sort(seeds.begin(), seeds.end(),
                   [&](std::uint32_t a, std::uint32_t b) { return in.objectness[cand[a]] > in.objectness[cand[b]]; });

  CandidateCloud cloud;
  cloud.xyz.resize(3 * cand.size());
  for (std::size_t c = 0; c < cand.size(); ++c)
    std::copy_n(in.xyz + 3 * static_cast<std::size_t>(cand[c]), 3, cloud.xyz.begin() + static_cast<std::ptrdiff_t>(3 * c));
  KdTree tree(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(kLeafSize));
  tree.buildIndex();

  std::vector<std::uint8_t> taken(cand.size(), 0);
  std::vector<std::pair<std::uint32_t, float>> hits;
  std::vector<std::uint32_t> members;
  const float gate2 = options_.gate_radius_m * options_.gate_radius_m;  // nanoflann takes r^2 for L2
  nanoflann::SearchParams params(32, 0.0f, false);

  for (const std::uint32_t s : seeds) {
    if (taken[s]) continue;
    const std::size_t seed = cand[s];
    // The seed leaves the pool whatever happens, so that the loop always advances.
    taken[s] = 1;
    ++result.seeds_tried;
    const SeedGaussian gaussian(in, options_, seed);
    hits.clear();
    tree.radiusSearch(&cloud.xyz[3 * s], gate2, hits, params);
    members.clear();
    members.push_back(s);
    result.evaluations += hits.size();
    for (const auto& hit : hits) {
      if (taken[hit.first]) continue;
      if (gaussian.isMember(cand[hit.first])) members.push_back(hit.first);
    }
    if (static_cast<int>(members.size()) < options_.min_cluster_size) continue;

    Instance inst;
    inst.id = static_cast<std::uint32_t>(result.instances.size() + 1);
    inst.size = members.size();
    inst.seed = seed;
    std::array<std::size_t, 256> votes{};
    double objectness = 0.0;
    for (const std::uint32_t c : members) {
      taken[c] = 1;
      const std::size_t i = cand[c];
      result.instance[i] = inst.id;
      ++votes[in.semantic[i]];
      objectness += in.objectness[i];
    }
    inst.majority_class = static_cast<int>(std::max_element(votes.begin(), votes.end()) - votes.begin());
    inst.mean_objectness = static_cast<float>(objectness / static_cast<double>(members.size()));
    result.instances.push_back(inst);
  }
  return result;
}

}  // namespace pls4d::clustering
