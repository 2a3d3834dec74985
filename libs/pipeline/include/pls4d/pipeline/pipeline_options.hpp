#pragma once
#include <string>

#include "pls4d/alignment/alignment_options.hpp"
#include "pls4d/clustering/clustering_options.hpp"
#include "pls4d/tracking/tracking_options.hpp"
#include "pls4d/volume/volume_options.hpp"

namespace pls4d::pipeline {

// Which stage produces the per-point network outputs.
enum class BackendKind {
  kNetwork,  // the trained KPConv network (checkpoint)
  kOracle,   // outputs constructed from ground truth: an upper bound of everything but the network
  // The network with one head's outputs replaced by the oracle's ("oracle:semantic" etc.): how
  // much of the gap to the oracle that head accounts for.
  kOracleSemantic,    // semantic class (and its probability, 1)
  kOracleObjectness,  // objectness
  kOracleEmbedding,   // embedding and variance
};

// Whether the backend reads ground truth (the oracle and the per-head oracles).
bool needsGroundTruth(BackendKind kind);

// Everything the chain needs; config/pipeline.yaml names the per-stage files (the single source
// of their values, so no field has a default here), paths relative to the folder of
// pipeline.yaml.
struct PipelineOptions {
  std::string label_config;  // semantic-kitti.yaml
  alignment::AlignmentOptions alignment;
  volume::VolumeOptions volume;
  clustering::ClusteringOptions clustering;
  tracking::TrackerOptions tracking;
  BackendKind backend{};
  std::string checkpoint;    // network backend: the model file
  int threads{};             // torch/BLAS threads of the network
  std::string device;        // cpu, cuda or cuda:N
  double class_prior{};      // network backend: strength of the class prior (class_prior.hpp)
  bool class_prior_keeps_kind{};  // class_prior_scope within_kind (true) or all
  int test_time_flips{};     // network backend: mirrored passes averaged in (model::InferenceOptions)
  bool upsample_to_parent{}; // network backend: upsample parent (true) or nearest (model::InferenceOptions)
  std::string source;        // the pipeline.yaml read
};

// Reads `pipeline:` of a YAML file and the stage files it names. Throws pls4d::Error (kIo,
// kConfig) naming the file and the key.
PipelineOptions loadPipelineOptions(const std::string& path);
// config/pipeline.yaml from defaultConfigDir().
PipelineOptions loadDefaultPipelineOptions();

BackendKind parseBackend(const std::string& name, const std::string& where);
const char* toString(BackendKind kind);

}  // namespace pls4d::pipeline
