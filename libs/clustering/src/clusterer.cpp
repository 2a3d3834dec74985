#include "pls4d/clustering/clusterer.hpp"

#include <algorithm>
#include <array>
#include <cstring>
#include <limits>
#include <utility>

#include <nanoflann.hpp>

#include "pls4d/clustering/membership.hpp"
#include "pls4d/core/error.hpp"

namespace pls4d::clustering {
namespace {

// Learning classes 1..8 are things (SemanticKITTI); only they are clustered.
bool isThing(std::uint8_t learning) { return learning >= 1 && learning <= 8; }

// nanoflann adaptor over a compact copy of the candidates' xyz (contiguous, cache friendly) with
// the bounding box gathered during the copy, which spares nanoflann a pass over the points.
struct CandidateCloud {
  std::vector<float> xyz;
  std::array<float, 3> low{}, high{};
  std::size_t kdtree_get_point_count() const { return xyz.size() / 3; }
  float kdtree_get_pt(std::size_t i, std::size_t dim) const { return xyz[3 * i + dim]; }
  template <class Bbox>
  bool kdtree_get_bbox(Bbox& bbox) const {
    for (std::size_t k = 0; k < 3; ++k) {
      bbox[k].low = low[k];
      bbox[k].high = high[k];
    }
    return true;
  }
};

using KdTree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, CandidateCloud>, CandidateCloud, 3,
                                                   std::uint32_t>;

// Large leaves: the tree is built once per volume over ~20-30k candidates but queried only once
// per seed (~50-100 times), so fewer levels to build outweigh longer leaf scans. Measured on
// the bench volume (median thread CPU, build + queries): 4.5 ms at 64, 3.3 at 256, 2.9 at 1024
// with queries growing; 256 keeps the queries as cheap as at 64.
constexpr std::size_t kLeafSize = 256;

// Seed order as one sortable integer: descending objectness, then ascending candidate index
// (what a stable sort on objectness gives). Floats map to unsigned integers in the same order
// by flipping the sign bit of positives and all bits of negatives; -0 is folded into +0 because
// the two compare equal.
std::uint64_t seedKey(float objectness, std::uint32_t c) {
  if (objectness == 0.0f) objectness = 0.0f;
  std::uint32_t bits = 0;
  std::memcpy(&bits, &objectness, sizeof bits);
  bits = (bits & 0x80000000u) ? ~bits : (bits | 0x80000000u);
  return (static_cast<std::uint64_t>(~bits) << 32) | c;
}

// Hits ahead whose rows are prefetched: about one memory latency of membership tests.
constexpr std::size_t kPrefetch = 8;

void prefetchRow(const ClusterInput& in, std::size_t i) {
  __builtin_prefetch(in.xyz + 3 * i);
  if (in.time != nullptr) __builtin_prefetch(in.time + i);
  if (in.embedding != nullptr) {
    // The first two cache lines: the early exit usually decides within them; the hardware
    // prefetcher follows a longer row by itself.
    const float* e = in.embedding + in.embedding_dim * i;
    __builtin_prefetch(e);
    __builtin_prefetch(e + 16);
  }
}

// Candidates in Morton order of a 64 x 64 grid over their x-y bounding box (counting sort, two
// passes): the tree build then splits mostly contiguous runs (predictable branches, local
// memory), and the points of one gate lie close together. Returns each candidate's new place.
std::vector<std::uint32_t> spatialOrder(const CandidateCloud& cloud) {
  constexpr int kBits = 6;
  constexpr std::uint32_t kCells = 1u << kBits;
  const std::size_t n = cloud.kdtree_get_point_count();
  std::array<float, 2> scale{};
  for (std::size_t k = 0; k < 2; ++k) {
    const float span = cloud.high[k] - cloud.low[k];
    scale[k] = span > 0.0f ? static_cast<float>(kCells) / span : 0.0f;
  }
  auto spread = [](std::uint32_t v) {  // bit i -> bit 2i
    v = (v | (v << 4)) & 0x0F0Fu;
    v = (v | (v << 2)) & 0x3333u;
    return (v | (v << 1)) & 0x5555u;
  };
  std::vector<std::uint32_t> code(n);
  std::vector<std::uint32_t> start(kCells * kCells + 1, 0);
  for (std::size_t c = 0; c < n; ++c) {
    std::uint32_t cell[2];
    for (std::size_t k = 0; k < 2; ++k) {
      float f = (cloud.xyz[3 * c + k] - cloud.low[k]) * scale[k];
      if (!(f > 0.0f)) f = 0.0f;  // also NaN: any cell keeps the result exact, only speed varies
      if (f > static_cast<float>(kCells - 1)) f = static_cast<float>(kCells - 1);
      cell[k] = static_cast<std::uint32_t>(f);
    }
    code[c] = spread(cell[0]) | (spread(cell[1]) << 1);
    ++start[code[c] + 1];
  }
  for (std::size_t b = 1; b < start.size(); ++b) start[b] += start[b - 1];
  for (std::size_t c = 0; c < n; ++c) code[c] = start[code[c]]++;
  return code;
}

}  // namespace

Clusterer::Clusterer(const ClusteringOptions& options) : options_(options) { validate(options_, "ClusteringOptions"); }

ClusterResult Clusterer::cluster(const ClusterInput& in) const {
  validate(in, options_);
  ClusterResult result;
  result.instance.assign(in.num_points, 0);

  // Candidates: predicted thing points of all scans of the volume, their xyz copied compactly
  // for the tree and their bounding box taken in the same pass.
  std::vector<std::uint32_t> cand;  // compact index -> volume index
  CandidateCloud cloud;
  cand.reserve(in.num_points / 4);
  cloud.xyz.reserve(3 * (in.num_points / 4));
  cloud.low.fill(std::numeric_limits<float>::infinity());
  cloud.high.fill(-std::numeric_limits<float>::infinity());
  for (std::size_t i = 0; i < in.num_points; ++i) {
    if (!isThing(in.semantic[i])) continue;
    cand.push_back(static_cast<std::uint32_t>(i));
    const float* p = in.xyz + 3 * i;
    for (std::size_t k = 0; k < 3; ++k) {
      cloud.xyz.push_back(p[k]);
      cloud.low[k] = std::min(cloud.low[k], p[k]);
      cloud.high[k] = std::max(cloud.high[k], p[k]);
    }
  }
  if (cand.empty()) return result;

  // Seeds can only be candidates above the stop threshold: sort just those, as plain integers.
  std::vector<std::uint64_t> seeds;
  for (std::uint32_t c = 0; c < cand.size(); ++c) {
    const float obj = in.objectness[cand[c]];
    if (obj >= options_.seed_min_objectness) seeds.push_back(seedKey(obj, c));
  }
  if (seeds.empty()) return result;
  std::sort(seeds.begin(), seeds.end());

  // Reorder the candidates spatially before building the tree; seed keys keep the volume order
  // for ties and are mapped through `slot`. Results do not depend on the order (the hit set is
  // exact; members are decided against the pool before any leaves it).
  const std::vector<std::uint32_t> slot = spatialOrder(cloud);  // old compact index -> new
  {
    std::vector<std::uint32_t> sorted(cand.size());
    std::vector<float> xyz(cloud.xyz.size());
    for (std::size_t c = 0; c < cand.size(); ++c) {
      sorted[slot[c]] = cand[c];
      std::copy_n(&cloud.xyz[3 * c], 3, &xyz[3 * static_cast<std::size_t>(slot[c])]);
    }
    cand.swap(sorted);
    cloud.xyz.swap(xyz);
  }

  KdTree tree(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(kLeafSize));
  tree.buildIndex();

  std::vector<std::uint8_t> taken(cand.size(), 0);
  std::vector<std::pair<std::uint32_t, float>> hits;
  std::vector<std::uint32_t> members;
  const float gate2 = options_.gate_radius_m * options_.gate_radius_m;  // nanoflann takes r^2 for L2
  nanoflann::SearchParams params(32, 0.0f, false);

  for (const std::uint64_t key : seeds) {
    const std::uint32_t s = slot[key & 0xFFFFFFFFu];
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
    // Hits come in tree order, i.e. scattered over the volume's arrays: fetch the rows a few
    // hits ahead so that the membership test does not wait on memory (measured: most of it).
    const std::size_t num_hits = hits.size();
    for (std::size_t h = 0; h < num_hits; ++h) {
      if (h + kPrefetch < num_hits) prefetchRow(in, cand[hits[h + kPrefetch].first]);
      const std::uint32_t c = hits[h].first;
      if (taken[c]) continue;
      if (gaussian.isMember(cand[c])) members.push_back(c);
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
