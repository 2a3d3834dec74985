#include "pls4d/pipeline/pipeline_options.hpp"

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

BackendKind parseBackend(const std::string& name, const std::string& where) {
  if (name == "network") return BackendKind::kNetwork;
  if (name == "oracle") return BackendKind::kOracle;
  throw Error(ErrorCode::kConfig, where, "backend '" + name + "' is not one of network, oracle");
}

const char* toString(BackendKind kind) { return kind == BackendKind::kNetwork ? "network" : "oracle"; }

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
  s.rejectUnknown();
  return o;
}

PipelineOptions loadDefaultPipelineOptions() { return loadPipelineOptions(configPath("pipeline.yaml")); }

}  // namespace pls4d::pipeline
