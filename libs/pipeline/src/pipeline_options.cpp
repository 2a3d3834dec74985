#include "pls4d/pipeline/pipeline_options.hpp"

#include <filesystem>
#include <set>

#include <yaml-cpp/yaml.h>

#include "pls4d/core/error.hpp"
#include "pls4d/core/paths.hpp"

namespace pls4d::pipeline {
namespace {

const std::set<std::string> kKeys = {"labels", "volume", "clustering", "tracking", "backend",
                                     "checkpoint", "threads", "device"};

std::string stringField(const YAML::Node& node, const std::string& key, const std::string& where) {
  const YAML::Node v = node[key];
  if (!v || !v.IsScalar()) throw Error(ErrorCode::kConfig, where + ": pipeline." + key, "missing or not a scalar");
  return v.Scalar();
}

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
  if (!std::filesystem::is_regular_file(path)) throw Error(ErrorCode::kIo, path, "cannot open pipeline configuration");
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw Error(ErrorCode::kConfig, path, std::string("YAML syntax: ") + e.what());
  }
  const YAML::Node node = root["pipeline"];
  if (!node || !node.IsMap()) throw Error(ErrorCode::kConfig, path, "missing section 'pipeline'");
  for (const auto& kv : node) {
    const auto key = kv.first.as<std::string>();
    if (!kKeys.count(key)) throw Error(ErrorCode::kConfig, path + ": pipeline." + key, "unknown key");
  }
  const auto base = std::filesystem::path(path).parent_path();
  PipelineOptions o;
  o.source = path;
  o.label_config = resolve(base, stringField(node, "labels", path));
  const auto volume_file = resolve(base, stringField(node, "volume", path));
  o.alignment = alignment::loadAlignmentOptions(volume_file);
  o.volume = volume::loadVolumeOptions(volume_file);
  o.clustering = clustering::loadClusteringOptions(resolve(base, stringField(node, "clustering", path)));
  o.tracking = tracking::loadTrackerOptions(resolve(base, stringField(node, "tracking", path)));
  o.backend = parseBackend(stringField(node, "backend", path), path + ": pipeline.backend");
  o.checkpoint = resolve(base, stringField(node, "checkpoint", path));
  o.device = stringField(node, "device", path);
  try {
    o.threads = std::stoi(stringField(node, "threads", path));
  } catch (const std::logic_error&) {
    throw Error(ErrorCode::kConfig, path + ": pipeline.threads", "not an integer");
  }
  if (o.threads < 1) throw Error(ErrorCode::kConfig, path + ": pipeline.threads", "must be at least 1");
  return o;
}

PipelineOptions loadDefaultPipelineOptions() { return loadPipelineOptions(configPath("pipeline.yaml")); }

}  // namespace pls4d::pipeline
