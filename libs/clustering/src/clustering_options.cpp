#include "pls4d/clustering/clustering_options.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include "pls4d/core/error.hpp"
#include "pls4d/core/paths.hpp"
#include "pls4d/core/yaml_section.hpp"

namespace pls4d::clustering {

const char* toString(Membership membership) {
  return membership == Membership::kGaussian ? "gaussian" : "reference_sum";
}

void validate(const ClusteringOptions& o, const std::string& where) {
  auto fail = [&](const std::string& field, const std::string& why) {
    throw Error(ErrorCode::kConfig, where + "." + field, why);
  };
  if (!o.use_embedding && !o.use_xyz && !o.use_time) fail("use_embedding", "at least one of use_embedding, use_xyz, use_time must be true");
  if (!(o.seed_min_objectness >= 0.0f && o.seed_min_objectness <= 1.0f)) fail("seed_min_objectness", "must be in [0, 1]");
  if (!(o.membership_threshold > 0.0f && o.membership_threshold <= 1.0f)) fail("membership_threshold", "must be in (0, 1]");
  if (!(o.gate_radius_m > 0.0f) || !std::isfinite(o.gate_radius_m)) fail("gate_radius_m", "must be a positive distance");
  if (o.min_cluster_size < 1) fail("min_cluster_size", "must be at least 1");
  if (!(o.variance_epsilon >= 0.0f) || !std::isfinite(o.variance_epsilon)) fail("variance_epsilon", "must be >= 0");
}

ClusteringOptions parseClusteringOptions(const std::string& yaml_text, const std::string& source) {
  const YAML::Node root = yaml::parseYaml(yaml_text, source);
  yaml::YamlSection s(root["clustering"], source + ": clustering");
  ClusteringOptions o;
  const auto membership = s.get<std::string>("membership");
  if (membership == "gaussian") {
    o.membership = Membership::kGaussian;
  } else if (membership == "reference_sum") {
    o.membership = Membership::kReferenceSum;
  } else {
    throw Error(ErrorCode::kConfig, s.where() + ".membership", "'" + membership + "' is not gaussian or reference_sum");
  }
  o.use_embedding = s.get<bool>("use_embedding");
  o.use_xyz = s.get<bool>("use_xyz");
  o.use_time = s.get<bool>("use_time");
  o.seed_min_objectness = s.get<float>("seed_min_objectness");
  o.seeds_from_current_scan = s.get<bool>("seeds_from_current_scan");
  o.membership_threshold = s.get<float>("membership_threshold");
  o.gate_radius_m = s.get<float>("gate_radius_m");
  o.min_cluster_size = s.get<int>("min_cluster_size");
  o.variance_epsilon = s.get<float>("variance_epsilon");
  s.rejectUnknown();
  validate(o, s.where());
  return o;
}

ClusteringOptions loadClusteringOptions(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error(ErrorCode::kIo, path, "cannot open clustering options");
  std::stringstream ss;
  ss << in.rdbuf();
  return parseClusteringOptions(ss.str(), path);
}

ClusteringOptions loadDefaultClusteringOptions() { return loadClusteringOptions(configPath("clustering.yaml")); }

}  // namespace pls4d::clustering
