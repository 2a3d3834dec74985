#include "pls4d/pipeline/pipeline_options.hpp"

#include <utility>

#include <filesystem>

#include "pls4d/core/error.hpp"
#include "pls4d/core/paths.hpp"
#include "pls4d/core/yaml_section.hpp"

namespace pls4d::pipeline {
namespace {

// Paths in pipeline.yaml are relative to the file's folder, so a copied config folder works.
std::string resolve(const std::filesystem::path& base, const std::string& p) {
  const std::filesystem::path path(p);
  return path.is_absolute() ? p : (base / path).lexically_normal().string();
}

}  // namespace

namespace {
constexpr std::pair<BackendKind, const char*> kBackendNames[] = {
    {BackendKind::kNetwork, "network"},
    {BackendKind::kOracle, "oracle"},
    {BackendKind::kOracleSemantic, "oracle:semantic"},
    {BackendKind::kOracleObjectness, "oracle:objectness"},
    {BackendKind::kOracleEmbedding, "oracle:embedding"},
};
}  // namespace

BackendKind parseBackend(const std::string& name, const std::string& where) {
  for (const auto& [kind, text] : kBackendNames) {
    if (name == text) return kind;
  }
  throw Error(ErrorCode::kConfig, where,
              "backend '" + name + "' is not one of network, oracle, oracle:semantic, oracle:objectness, oracle:embedding");
}

const char* toString(BackendKind kind) {
  for (const auto& [k, text] : kBackendNames) {
    if (k == kind) return text;
  }
  return "unknown";
}

bool needsGroundTruth(BackendKind kind) { return kind != BackendKind::kNetwork; }

PipelineOptions loadPipelineOptions(const std::string& path) {
  yaml::YamlSection top = yaml::YamlSection::topLevel(yaml::loadYamlFile(path, "pipeline configuration"), path);
  yaml::YamlSection s = top.section("pipeline");
  top.rejectUnknown();
  const auto base = std::filesystem::path(path).parent_path();
  PipelineOptions o;
  o.source = path;
  o.label_config = resolve(base, s.get<std::string>("labels"));
  const auto volume_file = resolve(base, s.get<std::string>("volume"));
  o.alignment = alignment::loadAlignmentOptions(volume_file);
  o.volume = volume::loadVolumeOptions(volume_file);
  o.clustering = clustering::loadClusteringOptions(resolve(base, s.get<std::string>("clustering")));
  o.tracking = tracking::loadTrackerOptions(resolve(base, s.get<std::string>("tracking")));
  o.backend = parseBackend(s.get<std::string>("backend"), s.where("backend"));
  o.checkpoint = resolve(base, s.get<std::string>("checkpoint"));
  o.device = s.get<std::string>("device");
  o.threads = s.get<int>("threads");
  s.inRange("threads", o.threads, 1, 256);
  o.class_prior = s.get<double>("class_prior");
  s.inRange("class_prior", o.class_prior, 0.0, 10.0);
  const auto scope = s.get<std::string>("class_prior_scope");
  if (scope != "within_kind" && scope != "all") {
    throw Error(ErrorCode::kConfig, s.where("class_prior_scope"), "'" + scope + "' is not one of within_kind, all");
  }
  o.class_prior_keeps_kind = scope == "within_kind";
  o.test_time_flips = s.get<int>("test_time_flips");
  s.inRange("test_time_flips", o.test_time_flips, 0, 3);
  const auto upsample = s.get<std::string>("upsample");
  if (upsample != "nearest" && upsample != "parent") {
    throw Error(ErrorCode::kConfig, s.where("upsample"), "'" + upsample + "' is not one of nearest, parent");
  }
  o.upsample_to_parent = upsample == "parent";
  s.rejectUnknown();
  return o;
}

PipelineOptions loadDefaultPipelineOptions() { return loadPipelineOptions(configPath("pipeline.yaml")); }

}  // namespace pls4d::pipeline
