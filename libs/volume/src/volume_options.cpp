#include "pls4d/volume/volume_options.hpp"

#include <cmath>

#include <yaml-cpp/yaml.h>

#include "pls4d/core/error.hpp"

namespace pls4d::volume {
namespace {

template <typename T>
T field(const YAML::Node& node, const std::string& name, const std::string& where) {
  const YAML::Node value = node[name];
  if (!value) throw Error(ErrorCode::kConfig, where + "." + name, "missing");
  try {
    return value.as<T>();
  } catch (const YAML::Exception&) {
    throw Error(ErrorCode::kConfig, where + "." + name,
                "not a valid value: '" + (value.IsScalar() ? value.Scalar() : "<non-scalar>") + "'");
  }
}

}  // namespace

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

void validate(const VolumeOptions& o, const std::string& where) {
  auto fail = [&](const std::string& name, const std::string& what) {
    throw Error(ErrorCode::kConfig, where + "." + name, what);
  };
  if (o.tau < 1 || o.tau > 8) fail("tau", "must be in 1..8");
  if (!(o.ratio > 0.0 && o.ratio <= 1.0)) fail("ratio", "must be in (0, 1]");
  if (!(o.offset > 0.0 && std::isfinite(o.offset))) fail("offset", "must be > 0 (weights must stay positive)");
  if (!(o.radius > 0.0)) fail("radius", "must be > 0");
  if (o.thing_budget == 0) fail("thing_budget", "must be > 0");
  if (!(o.voxel_size > 0.0f && std::isfinite(o.voxel_size))) fail("voxel_size", "must be > 0");
  if (!(o.objectness_sigma > 0.0f && std::isfinite(o.objectness_sigma))) fail("objectness_sigma", "must be > 0");
}

VolumeOptions loadVolumeOptions(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw Error(ErrorCode::kIo, path, "cannot open configuration");
  } catch (const YAML::Exception& e) {
    throw Error(ErrorCode::kConfig, path, std::string("YAML syntax: ") + e.what());
  }
  const YAML::Node node = root["volume"];
  if (!node || !node.IsMap()) throw Error(ErrorCode::kConfig, path, "missing mapping 'volume'");
  const std::string where = path + ": volume";
  VolumeOptions o;
  o.strategy = parseStrategy(field<std::string>(node, "strategy", where), where + ".strategy");
  o.tau = field<int>(node, "tau", where);
  o.ratio = field<double>(node, "ratio", where);
  o.offset = field<double>(node, "offset", where);
  o.radius = field<double>(node, "radius", where);
  const long long budget = field<long long>(node, "thing_budget", where);
  if (budget <= 0) throw Error(ErrorCode::kConfig, where + ".thing_budget", "must be > 0");
  o.thing_budget = static_cast<std::size_t>(budget);
  o.voxel_size = field<float>(node, "voxel_size", where);
  o.seed = field<std::uint64_t>(node, "seed", where);
  const std::string mode = field<std::string>(node, "mode", where);
  if (mode == "inference") {
    o.mode = Mode::kInference;
  } else if (mode == "training") {
    o.mode = Mode::kTraining;
  } else {
    throw Error(ErrorCode::kConfig, where + ".mode", "unknown mode '" + mode + "' (inference, training)");
  }
  o.objectness_sigma = field<float>(node, "objectness_sigma", where);
  validate(o, where);
  return o;
}

}  // namespace pls4d::volume
