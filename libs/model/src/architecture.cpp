#include "pls4d/model/architecture.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <vector>

#include "pls4d/core/error.hpp"
#include "pls4d/core/paths.hpp"
#include "pls4d/core/yaml_section.hpp"
#include "pls4d/model/network_io.hpp"

namespace pls4d::model {
namespace {

BlockKind blockKind(const std::string& name, const std::string& where) {
  if (name == "simple") return BlockKind::kSimple;
  if (name == "resnetb") return BlockKind::kResnetb;
  if (name == "resnetb_strided") return BlockKind::kResnetbStrided;
  throw Error(ErrorCode::kConfig, where, "unknown block '" + name + "' (simple, resnetb, resnetb_strided)");
}

InputFeature inputFeature(const std::string& name, const std::string& where) {
  if (name == "one") return InputFeature::kOne;
  if (name == "z") return InputFeature::kSensorZ;
  if (name == "remission") return InputFeature::kRemission;
  if (name == "time") return InputFeature::kTime;
  throw Error(ErrorCode::kConfig, where, "unknown input '" + name + "' (one, z, remission, time)");
}

}  // namespace

const char* toString(InputFeature feature) {
  switch (feature) {
    case InputFeature::kOne: return "one";
    case InputFeature::kSensorZ: return "z";
    case InputFeature::kRemission: return "remission";
    case InputFeature::kTime: return "time";
  }
  return "?";
}

bool Architecture::reads(InputFeature f) const { return std::find(inputs.begin(), inputs.end(), f) != inputs.end(); }

const char* toString(BlockKind kind) {
  switch (kind) {
    case BlockKind::kSimple: return "simple";
    case BlockKind::kResnetb: return "resnetb";
    case BlockKind::kResnetbStrided: return "resnetb_strided";
  }
  return "?";
}

int Architecture::numStrided() const {
  int n = 0;
  for (auto k : encoder) n += k == BlockKind::kResnetbStrided ? 1 : 0;
  return n;
}

double Architecture::grid(int level) const { return first_grid * std::pow(2.0, level); }

Architecture parseArchitecture(const std::string& yaml_text, const std::string& source) {
  const YAML::Node root = yaml::parseYaml(yaml_text, source);
  auto top = yaml::YamlSection::topLevel(root, source);
  auto f = top.section("architecture");
  top.rejectUnknown();

  Architecture a;
  a.format_version = f.get<int>("format_version");
  if (a.format_version != 1) {
    throw Error(ErrorCode::kConfig, f.where("format_version"),
                "unsupported version " + std::to_string(a.format_version) + " (this build reads 1)");
  }
  const int count = f.get("in_features", -1);
  const bool has_count = count != -1;
  a.in_features = has_count ? count : a.in_features;
  const auto input_names = f.get("inputs", std::vector<std::string>{"-"});
  a.num_classes = f.get("num_classes", a.num_classes);
  a.first_grid = f.get<double>("first_grid");
  a.conv_radius = f.get("conv_radius", a.conv_radius);
  a.kernel_extent = f.get("kernel_extent", a.kernel_extent);
  a.kernel_points = f.get("kernel_points", a.kernel_points);
  a.max_neighbors = f.get<std::vector<int>>("max_neighbors");
  a.first_features = f.get<int>("first_features");
  const auto blocks = f.get<std::vector<std::string>>("encoder");
  a.feature_dim = f.get<int>("feature_dim");
  a.head_features = f.get("head_features", a.head_features);
  a.embedding_dim = f.get<int>("embedding_dim");
  a.bn_momentum = f.get("bn_momentum", a.bn_momentum);
  a.leaky_slope = f.get("leaky_slope", a.leaky_slope);
  a.variance_epsilon = f.get("variance_epsilon", a.variance_epsilon);
  f.rejectUnknown();

  f.inRange("in_features", a.in_features, 1, 64);
  if (input_names.empty()) {
    throw Error(ErrorCode::kConfig, f.where("inputs"), "needs at least one input");
  } else if (input_names != std::vector<std::string>{"-"}) {
    a.inputs.clear();
    for (std::size_t i = 0; i < input_names.size(); ++i) {
      const auto feature = inputFeature(input_names[i], f.where("inputs[" + std::to_string(i) + "]"));
      if (a.reads(feature)) throw Error(ErrorCode::kConfig, f.where("inputs"), "names '" + input_names[i] + "' twice");
      a.inputs.push_back(feature);
    }
    if (has_count && a.in_features != static_cast<int>(a.inputs.size()))
      throw Error(ErrorCode::kConfig, f.where("in_features"),
                  std::to_string(a.in_features) + " but inputs names " + std::to_string(a.inputs.size()));
    a.in_features = static_cast<int>(a.inputs.size());
  } else if (a.in_features <= 2) {
    a.inputs.resize(static_cast<std::size_t>(a.in_features));
  } else {
    throw Error(ErrorCode::kConfig, f.where("in_features"), "more than 2 needs 'inputs' to name them");
  }
  f.inRange("num_classes", a.num_classes, 1, 1000);
  f.positive("first_grid", a.first_grid);
  f.positive("conv_radius", a.conv_radius);
  f.positive("kernel_extent", a.kernel_extent);
  f.inRange("kernel_points", a.kernel_points, 1, 100);
  f.inRange("first_features", a.first_features, 4, 16384);
  f.inRange("feature_dim", a.feature_dim, 1, 16384);
  f.inRange("head_features", a.head_features, 1, 16384);
  f.inRange("embedding_dim", a.embedding_dim, 1, kMaxEmbeddingDim);
  f.inRange("bn_momentum", a.bn_momentum, 0.0, 1.0);
  f.inRange("leaky_slope", a.leaky_slope, 0.0, 1.0);
  f.positive("variance_epsilon", a.variance_epsilon);
  // resnetb splits its width by 4.
  if (a.first_features % 4 != 0) throw Error(ErrorCode::kConfig, f.where("first_features"), "must be a multiple of 4");
  for (int h : a.max_neighbors)
    if (h < 1 || h > 256) throw Error(ErrorCode::kConfig, f.where("max_neighbors"), "each entry must lie in [1, 256]");
  if (blocks.empty()) throw Error(ErrorCode::kConfig, f.where("encoder"), "needs at least one block");
  for (std::size_t i = 0; i < blocks.size(); ++i)
    a.encoder.push_back(blockKind(blocks[i], f.where("encoder[" + std::to_string(i) + "]")));
  if (a.encoder.front() != BlockKind::kSimple) throw Error(ErrorCode::kConfig, f.where("encoder[0]"), "must be 'simple'");
  if (a.encoder.back() == BlockKind::kResnetbStrided) {
    throw Error(ErrorCode::kConfig, f.where("encoder"), "must not end with a strided block");
  }
  if (a.numStrided() + 1 != a.numLevels()) {
    throw Error(ErrorCode::kConfig, f.where("max_neighbors"),
                "needs one entry per level: " + std::to_string(a.numStrided() + 1) + " levels (strided blocks + 1), got " +
                    std::to_string(a.numLevels()));
  }
  a.yaml_text = yaml_text;
  a.source = source;
  return a;
}

Architecture loadArchitecture(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error(ErrorCode::kIo, path, "cannot open model configuration");
  std::stringstream ss;
  ss << in.rdbuf();
  return parseArchitecture(ss.str(), path);
}

Architecture loadShippedArchitecture(const std::string& name) {
  return loadArchitecture(configPath("model/" + name + ".yaml"));
}

std::string firstDifference(const Architecture& a, const Architecture& b) {
#define PLS4D_CMP(field) \
  if (a.field != b.field) return #field
  PLS4D_CMP(format_version);
  PLS4D_CMP(in_features);
  PLS4D_CMP(inputs);
  PLS4D_CMP(num_classes);
  PLS4D_CMP(first_grid);
  PLS4D_CMP(conv_radius);
  PLS4D_CMP(kernel_extent);
  PLS4D_CMP(kernel_points);
  PLS4D_CMP(max_neighbors);
  PLS4D_CMP(first_features);
  PLS4D_CMP(encoder);
  PLS4D_CMP(feature_dim);
  PLS4D_CMP(head_features);
  PLS4D_CMP(embedding_dim);
  PLS4D_CMP(bn_momentum);
  PLS4D_CMP(leaky_slope);
  PLS4D_CMP(variance_epsilon);
#undef PLS4D_CMP
  return "";
}

bool inputsWiden(const Architecture& stored, const Architecture& wider) {
  if (stored.inputs.size() >= wider.inputs.size() ||
      !std::equal(stored.inputs.begin(), stored.inputs.end(), wider.inputs.begin()))
    return false;
  Architecture same = stored;
  same.inputs = wider.inputs;
  same.in_features = wider.in_features;
  return firstDifference(same, wider).empty();
}

std::string fineTuneDifference(const Architecture& stored, const Architecture& target) {
  Architecture regridded = stored;
  regridded.first_grid = target.first_grid;
  if (inputsWiden(regridded, target)) return "";
  return firstDifference(regridded, target);
}

}  // namespace pls4d::model
