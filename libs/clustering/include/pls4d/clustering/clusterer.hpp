#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

#include "pls4d/clustering/cluster_input.hpp"
#include "pls4d/clustering/clustering_options.hpp"

namespace pls4d::clustering {

// One cluster of a volume. Ids are 1..K, local to the volume, in seed order.
struct Instance {
  std::uint32_t id = 0;
  std::size_t size = 0;          // points, seed included
  int majority_class = 0;        // most frequent predicted learning class of its points
  float mean_objectness = 0.0f;
  std::size_t seed = 0;          // index of the seed point in the volume
};

struct ClusterResult {
  std::vector<std::uint32_t> instance;  // per volume point: instance id, 0 = none
  std::vector<Instance> instances;      // instances[k].id == k + 1
  std::size_t seeds_tried = 0;          // seeds evaluated, kept or not (a cost diagnostic)
  std::size_t evaluations = 0;          // membership evaluations
};

// Seeds in decreasing objectness among predicted thing points; each seed claims the pool's
// candidates within the gate whose membership is >= the threshold; stops when the best remaining
// objectness is below seed_min_objectness. Cost: one kd-tree over candidate xyz plus, per seed,
// the candidates inside its gate, never points x instances.
class Clusterer {
 public:
  // Throws pls4d::Error(kConfig) for invalid options.
  explicit Clusterer(const ClusteringOptions& options);
  // Throws pls4d::Error(kInvalidArgument) for inputs missing what the options need.
  ClusterResult cluster(const ClusterInput& input) const;
  const ClusteringOptions& options() const { return options_; }

 private:
  ClusteringOptions options_;
};

}  // namespace pls4d::clustering
