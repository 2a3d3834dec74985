#pragma once
#include <string>

namespace pls4d::clustering {

// How a candidate's membership probability under a seed is computed.
enum class Membership {
  // exp(-1/2 sum_d (x_d - mu_d)^2 / s2_d): the paper's Eq. 1 without the normaliser, so that a
  // threshold of 0.5 means what it does in the spatial-embedding literature (Neven et al.).
  kGaussian,
  // sum_d exp(-(x_d - mu_d)^2 / (2 s2_d)) / sum_d s2_d: what the reference code computes; use it
  // with checkpoints trained by that code.
  kReferenceSum,
};

// Inference clustering of a 4D volume (paper Sec. 3.1 "Inference"). Values live in
// config/clustering.yaml; the defaults here are the paper's / reference code's.
struct ClusteringOptions {
  Membership membership = Membership::kGaussian;
  // Which parts of [embedding, x, y, z, t] enter the membership (the paper's Table 3 ablation:
  // xyz, xyzt, embedding only, embedding + xyzt). At least one must be on.
  bool use_embedding = true;
  bool use_xyz = true;
  bool use_time = true;
  // Seeds are drawn while the best remaining candidate's objectness is at least this.
  float seed_min_objectness = 0.7f;
  // true: only points of the current scan (time 0) seed clusters, which may still take in past
  // points; every instance is then anchored where the output is. false: any scan (the paper).
  bool seeds_from_current_scan = false;
  // A candidate with p >= this joins the seed's cluster and leaves the pool.
  float membership_threshold = 0.5f;
  // Only candidates within this 3-D distance of the seed are evaluated (reference: sqrt(20) m).
  float gate_radius_m = 4.47f;
  // Clusters with fewer points (seed included) are dropped; their members stay candidates.
  int min_cluster_size = 2;
  // Added to every variance before use (the reference code's 1e-5); keeps a ReLU variance of 0
  // from dividing by zero.
  float variance_epsilon = 1e-5f;
};

// Whether a point may seed an instance: the clusterer's rule, which the inference worker's message
// follows too (it carries variance rows for these points alone, service::SeedCandidates).
inline bool isSeedCandidate(float objectness, bool in_current_scan, float seed_min_objectness,
                            bool seeds_from_current_scan) {
  return objectness >= seed_min_objectness && (!seeds_from_current_scan || in_current_scan);
}

// Throws pls4d::Error(kConfig) naming the field when a value is outside its range.
void validate(const ClusteringOptions& options, const std::string& where);

// Reads the `clustering:` section of a YAML file; every field must be present (the file is the
// single source of values), unknown keys are errors. Throws pls4d::Error (kIo, kConfig).
ClusteringOptions loadClusteringOptions(const std::string& path);
ClusteringOptions parseClusteringOptions(const std::string& yaml_text, const std::string& source);
// config/clustering.yaml from defaultConfigDir().
ClusteringOptions loadDefaultClusteringOptions();

const char* toString(Membership membership);

}  // namespace pls4d::clustering
