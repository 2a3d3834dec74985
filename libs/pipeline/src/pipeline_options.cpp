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

// A key that names one of two values: true for the first. Anything else is a config error
// naming the key.
bool firstOfTwo(yaml::YamlSection& s, const std::string& key, const std::string& first, const std::string& second) {
  const auto value = s.get<std::string>(key);
  if (value != first && value != second) {
    throw Error(ErrorCode::kConfig, s.where(key), "'" + value + "' is not one of " + first + ", " + second);
  }
  return value == first;
}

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
  o.class_prior_keeps_kind = firstOfTwo(s, "class_prior_scope", "within_kind", "all");
  o.test_time_flips = s.get<int>("test_time_flips");
  s.inRange("test_time_flips", o.test_time_flips, 0, 3);
  o.upsample_to_parent = !firstOfTwo(s, "upsample", "nearest", "parent");
  s.rejectUnknown();
  return o;
}

PipelineOptions loadDefaultPipelineOptions() { return loadPipelineOptions(configPath("pipeline.yaml")); }

}  // namespace pls4d::pipeline
