#include "pls4d/clustering/cluster_input.hpp"

#include "pls4d/clustering/clustering_options.hpp"
#include "pls4d/core/error.hpp"

namespace pls4d::clustering {

void validate(const ClusterInput& in, const ClusteringOptions& o) {
  if (in.num_points == 0) return;
  auto need = [](const void* p, const char* field) {
    if (p == nullptr) throw Error(ErrorCode::kInvalidArgument, std::string("ClusterInput.") + field, "missing (null) but required");
  };
  // xyz is always needed: the spatial gate uses it.
  need(in.xyz, "xyz");
  need(in.objectness, "objectness");
  need(in.semantic, "semantic");
  if (in.row == nullptr) need(in.variance, "variance");
  if (o.use_time || o.seeds_from_current_scan) need(in.time, "time");
  if (o.use_embedding) {
    if (in.embedding_dim == 0) throw Error(ErrorCode::kInvalidArgument, "ClusterInput.embedding_dim", "is 0 but use_embedding is on");
    if (in.row == nullptr) need(in.embedding, "embedding");
  }
}

}  // namespace pls4d::clustering
