#include "pls4d/clustering/clusterer.hpp"

#include <algorithm>
#include <array>
#include <cstring>
#include <memory>
#include <limits>
#include <utility>

#include <nanoflann.hpp>

#include "pls4d/clustering/membership.hpp"
#include "pls4d/core/error.hpp"

namespace pls4d::clustering {
namespace {

// Learning classes 1..8 are things (SemanticKITTI); only they are clustered.
bool isThing(std::uint8_t learning) { return learning >= 1 && learning <= 8; }

// A compact copy of the candidates' xyz (contiguous, cache friendly) with the bounding box
// gathered during the copy; spatialOrder() cuts it into the BlockClouds the trees index.
struct CandidateCloud {
  std::vector<float> xyz;
  std::array<float, 3> low{}, high{};
  std::size_t size() const { return xyz.size() / 3; }
};

// One spatial block of the reordered candidates: a view of their contiguous xyz.
struct BlockCloud {
  const float* xyz = nullptr;
  std::size_t size = 0;
  std::array<float, 3> low{}, high{};
  std::size_t kdtree_get_point_count() const { return size; }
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

using KdTree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, BlockCloud>, BlockCloud, 3, std::uint32_t>;

// A nanoflann tree per block: the Morton counting sort already did the top levels of the split
// (4 x 4 blocks), which nanoflann would otherwise do with several passes over all points each.
struct Block {
  BlockCloud cloud;
  std::uint32_t begin = 0;  // first reordered candidate of the block
  std::unique_ptr<KdTree> tree;
};

// Large leaves: the trees are built once per volume over ~20-30k candidates but queried only
// once per seed (~50-100 times), so fewer levels to build outweigh longer leaf scans (bench
// volume, whole clustering, thread CPU, mean of two medians: 32 -> 6.3, 64 -> 5.8, 128 -> 6.4,
// 256 -> 5.2, 512 -> 5.6 ms; noisy on the shared machine).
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

// Widest embedding whose rows are repacked in spatial order (see cluster()).
constexpr std::size_t kPackMaxDim = 64;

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
struct SpatialOrder {
  std::vector<std::uint32_t> slot;         // old compact index -> new
  std::vector<std::uint32_t> block_begin;  // kBlocks + 1 offsets into the new order
};
constexpr std::uint32_t kBlockShift = 8;  // Morton code >> 8: 4 x 4 blocks of 16 x 16 cells
constexpr std::uint32_t kBlocks = 16;

SpatialOrder spatialOrder(const CandidateCloud& cloud) {
  constexpr int kBits = 6;
  constexpr std::uint32_t kCells = 1u << kBits;
  const std::size_t n = cloud.size();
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
  SpatialOrder order;
  for (std::uint32_t b = 0; b <= kBlocks; ++b) order.block_begin.push_back(start[b << kBlockShift]);
  for (std::size_t c = 0; c < n; ++c) code[c] = start[code[c]]++;
  order.slot = std::move(code);
  return order;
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
    if (isSeedCandidate(obj, in.time[cand[c]] == 0.0f, options_.seed_min_objectness, options_.seeds_from_current_scan))
      seeds.push_back(seedKey(obj, c));
  }
  if (seeds.empty()) return result;
  std::sort(seeds.begin(), seeds.end());

  // Reorder the candidates spatially before building the tree; seed keys keep the volume order
  // for ties and are mapped through `slot`. Results do not depend on the order (the hit set is
  // exact; members are decided against the pool before any leaves it).
  const SpatialOrder order = spatialOrder(cloud);
  const std::vector<std::uint32_t>& slot = order.slot;
  // With narrow embeddings the rows the membership tests read are repacked in the same order,
  // so that the candidates of one gate lie together in memory instead of scattered over the
  // volume. Measured (thread CPU, whole clustering): 32-d 7.5 -> 6.4 ms; 256-d 16.4 -> 19.9 ms,
  // the copy of every candidate's row costing more than the scattered reads of the gate hits.
  // Rows sent for the things alone (in.row) are always repacked: the tests below then read
  // every row by candidate.
  const bool pack = !options_.use_embedding || in.embedding_dim <= kPackMaxDim || in.row != nullptr;
  const std::size_t dim = pack && options_.use_embedding ? in.embedding_dim : 0;
  std::vector<float> time, embedding;
  {
    std::vector<std::uint32_t> sorted(cand.size());
    std::vector<float> xyz(cloud.xyz.size());
    if (pack && options_.use_time) time.resize(cand.size());
    embedding.resize(cand.size() * dim);
    for (std::size_t c = 0; c < cand.size(); ++c) {
      const std::size_t to = slot[c], from = cand[c];
      sorted[to] = cand[c];
      std::copy_n(&cloud.xyz[3 * c], 3, &xyz[3 * to]);
      if (!time.empty()) time[to] = in.time[from];
      if (dim > 0) std::copy_n(in.embedding + dim * in.rowOf(from), dim, embedding.data() + dim * to);
    }
    cand.swap(sorted);
    cloud.xyz.swap(xyz);
  }
  ClusterInput packed = in;
  packed.num_points = cand.size();
  packed.xyz = cloud.xyz.data();
  packed.time = time.empty() ? nullptr : time.data();
  packed.embedding = dim > 0 ? embedding.data() : nullptr;
  packed.variance = nullptr;  // only the seeds' rows are read, straight from the volume
  packed.row = nullptr;
  const ClusterInput& rows = pack ? packed : in;
  auto row = [&](std::uint32_t c) -> std::size_t { return pack ? c : cand[c]; };

  std::vector<Block> blocks;
  blocks.reserve(kBlocks);  // never reallocated: each tree refers to its block's cloud
  for (std::uint32_t b = 0; b < kBlocks; ++b) {
    const std::uint32_t begin = order.block_begin[b], end = order.block_begin[b + 1];
    if (begin == end) continue;
    Block block;
    block.begin = begin;
    block.cloud.xyz = &cloud.xyz[3 * static_cast<std::size_t>(begin)];
    block.cloud.size = end - begin;
    block.cloud.low.fill(std::numeric_limits<float>::infinity());
    block.cloud.high.fill(-std::numeric_limits<float>::infinity());
    for (std::size_t c = 0; c < block.cloud.size; ++c)
      for (std::size_t k = 0; k < 3; ++k) {
        block.cloud.low[k] = std::min(block.cloud.low[k], block.cloud.xyz[3 * c + k]);
        block.cloud.high[k] = std::max(block.cloud.high[k], block.cloud.xyz[3 * c + k]);
      }
    blocks.push_back(std::move(block));
    // Built (by the constructor, once) after the move: the tree keeps a reference to its cloud.
    blocks.back().tree = std::make_unique<KdTree>(3, blocks.back().cloud, nanoflann::KDTreeSingleIndexAdaptorParams(kLeafSize));
  }

  std::vector<std::uint8_t> taken(cand.size(), 0);
  std::vector<std::pair<std::uint32_t, float>> hits, block_hits;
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
    const SeedGaussian gaussian(rows, options_, row(s), in.variance + in.rowOf(seed) * in.varianceStride(), seed);
    hits.clear();
    const float* q = &cloud.xyz[3 * static_cast<std::size_t>(s)];
    for (const Block& block : blocks) {
      // Skip blocks whose box lies at or beyond the gate: none of their points could be hits.
      float box2 = 0.0f;
      for (std::size_t k = 0; k < 3; ++k) {
        const float gap = std::max({block.cloud.low[k] - q[k], 0.0f, q[k] - block.cloud.high[k]});
        box2 += gap * gap;
      }
      if (!(box2 < gate2)) continue;
      block.tree->radiusSearch(q, gate2, block_hits, params);
      for (const auto& hit : block_hits) hits.emplace_back(hit.first + block.begin, hit.second);
    }
    members.clear();
    members.push_back(s);
    result.evaluations += hits.size();
    // Hits come in tree order, scattered over the rows: fetch the rows a few hits ahead so that
    // the membership test waits less on memory (one timed run, before the repacking: membership
    // tests 3.5 -> 2.0 ms at 32-d; noisy).
    const std::size_t num_hits = hits.size();
    for (std::size_t h = 0; h < num_hits; ++h) {
      if (h + kPrefetch < num_hits) prefetchRow(rows, row(hits[h + kPrefetch].first));
      const std::uint32_t c = hits[h].first;
      if (taken[c]) continue;
      if (gaussian.isMember(row(c))) members.push_back(c);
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
