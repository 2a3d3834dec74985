#include "pls4d/volume/volume_options.hpp"

#include <cmath>

#include "pls4d/core/error.hpp"
#include "pls4d/core/yaml_section.hpp"

namespace pls4d::volume {

const char* toString(Strategy strategy) {
  switch (strategy) {
    case Strategy::kThing: return "thing";
    case Strategy::kImportance: return "importance";
    case Strategy::kDecay: return "decay";
    case Strategy::kStride: return "stride";
  }
  return "unknown";
}

Strategy parseStrategy(const std::string& name, const std::string& where) {
  for (Strategy s : {Strategy::kThing, Strategy::kImportance, Strategy::kDecay, Strategy::kStride}) {
    if (name == toString(s)) return s;
  }
  throw Error(ErrorCode::kConfig, where, "unknown strategy '" + name + "' (thing, importance, decay, stride)");
}

const char* toString(MissingPredictions fallback) {
  switch (fallback) {
    case MissingPredictions::kNearest: return "nearest";
    case MissingPredictions::kUniform: return "uniform";
  }
  return "unknown";
}

MissingPredictions parseMissingPredictions(const std::string& name, const std::string& where) {
  for (MissingPredictions m : {MissingPredictions::kNearest, MissingPredictions::kUniform}) {
    if (name == toString(m)) return m;
  }
  throw Error(ErrorCode::kConfig, where, "unknown fallback '" + name + "' (nearest, uniform)");
}

void validate(const VolumeOptions& o, const std::string& where) {
  auto fail = [&](const std::string& name, const std::string& what) {
    throw Error(ErrorCode::kConfig, where + "." + name, what);
  };
  if (o.tau < 1 || o.tau > kMaxTau) fail("tau", "must be in 1.." + std::to_string(kMaxTau));
  if (!(o.ratio > 0.0 && o.ratio <= 1.0)) fail("ratio", "must be in (0, 1]");
  if (!(o.offset > 0.0 && std::isfinite(o.offset))) fail("offset", "must be > 0 (weights must stay positive)");
  if (!(o.radius > 0.0)) fail("radius", "must be > 0");
  if (o.thing_budget == 0) fail("thing_budget", "must be > 0");
  if (!(o.voxel_size > 0.0f && std::isfinite(o.voxel_size))) fail("voxel_size", "must be > 0");
  if (!(o.objectness_sigma > 0.0f && std::isfinite(o.objectness_sigma))) fail("objectness_sigma", "must be > 0");
}

VolumeOptions loadVolumeOptions(const std::string& path) {
  const YAML::Node root = yaml::loadYamlFile(path, "configuration");
  yaml::YamlSection s(root["volume"], path + ": volume");
  VolumeOptions o;
  o.strategy = parseStrategy(s.get<std::string>("strategy"), s.where("strategy"));
  o.tau = s.get<int>("tau");
  o.ratio = s.get<double>("ratio");
  o.offset = s.get<double>("offset");
  o.radius = s.get<double>("radius");
  const auto budget = s.get<long long>("thing_budget");
  s.positive("thing_budget", budget);
  o.thing_budget = static_cast<std::size_t>(budget);
  o.voxel_size = s.get<float>("voxel_size");
  o.seed = s.get<std::uint64_t>("seed");
  const auto mode = s.get<std::string>("mode");
  if (mode == "inference") {
    o.mode = Mode::kInference;
  } else if (mode == "training") {
    o.mode = Mode::kTraining;
  } else {
    throw Error(ErrorCode::kConfig, s.where("mode"), "unknown mode '" + mode + "' (inference, training)");
  }
  o.objectness_sigma = s.get<float>("objectness_sigma");
  o.missing_predictions =
      parseMissingPredictions(s.get<std::string>("missing_predictions"), s.where("missing_predictions"));
  s.rejectUnknown();
  validate(o, s.where());
  return o;
}

}  // namespace pls4d::volume
