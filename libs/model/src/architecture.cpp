#include "pls4d/model/architecture.hpp"

#include <cmath>

#include "pls4d/core/paths.hpp"
#include "yaml_fields.hpp"

namespace pls4d::model {
namespace {

BlockKind blockKind(const std::string& name, const std::string& where) {
  if (name == "simple") return BlockKind::kSimple;
  if (name == "resnetb") return BlockKind::kResnetb;
  if (name == "resnetb_strided") return BlockKind::kResnetbStrided;
  throw Error(ErrorCode::kConfig, where, "unknown block '" + name + "' (simple, resnetb, resnetb_strided)");
}

}  // namespace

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
  const YAML::Node root = detail::parseYaml(yaml_text, source);
  if (!root || !root.IsMap()) throw Error(ErrorCode::kConfig, source, "expected a mapping with 'architecture'");
  detail::Fields top(root, source, "");
  Architecture a;
  detail::Fields f(top.child("architecture"), source, "architecture");
  top.rejectUnknown();

  f.required("format_version", a.format_version);
  if (a.format_version != 1) {
    throw Error(ErrorCode::kConfig, f.where("format_version"),
                "unsupported version " + std::to_string(a.format_version) + " (this build reads 1)");
  }
  f.optional("in_features", a.in_features);
  f.optional("num_classes", a.num_classes);
  f.required("first_grid", a.first_grid);
  f.optional("conv_radius", a.conv_radius);
  f.optional("kernel_extent", a.kernel_extent);
  f.optional("kernel_points", a.kernel_points);
  f.required("max_neighbors", a.max_neighbors);
  f.required("first_features", a.first_features);
  std::vector<std::string> blocks;
  f.required("encoder", blocks);
  f.required("feature_dim", a.feature_dim);
  f.optional("head_features", a.head_features);
  f.required("embedding_dim", a.embedding_dim);
  f.optional("bn_momentum", a.bn_momentum);
  f.optional("leaky_slope", a.leaky_slope);
  f.optional("variance_epsilon", a.variance_epsilon);
  f.rejectUnknown();

  f.inRange("in_features", a.in_features, 1, 64);
  f.inRange("num_classes", a.num_classes, 1, 1000);
  f.positive("first_grid", a.first_grid);
  f.positive("conv_radius", a.conv_radius);
  f.positive("kernel_extent", a.kernel_extent);
  f.inRange("kernel_points", a.kernel_points, 1, 100);
  f.inRange("first_features", a.first_features, 4, 16384);
  f.inRange("feature_dim", a.feature_dim, 1, 16384);
  f.inRange("head_features", a.head_features, 1, 16384);
  f.inRange("embedding_dim", a.embedding_dim, 1, 4096);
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
  return parseArchitecture(detail::readTextFile(path, "model configuration"), path);
}

Architecture loadShippedArchitecture(const std::string& name) {
  return loadArchitecture(configPath("model/" + name + ".yaml"));
}

std::string firstDifference(const Architecture& a, const Architecture& b) {
#define PLS4D_CMP(field) \
  if (a.field != b.field) return #field
  PLS4D_CMP(format_version);
  PLS4D_CMP(in_features);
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

}  // namespace pls4d::model
