#include "pls4d/alignment/alignment_options.hpp"

#include <yaml-cpp/yaml.h>

#include "pls4d/core/error.hpp"

namespace pls4d::alignment {

AlignmentOptions loadAlignmentOptions(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw Error(ErrorCode::kIo, path, "cannot open configuration");
  } catch (const YAML::Exception& e) {
    throw Error(ErrorCode::kConfig, path, std::string("YAML syntax: ") + e.what());
  }
  const YAML::Node node = root["alignment"];
  if (!node || !node.IsMap()) throw Error(ErrorCode::kConfig, path, "missing mapping 'alignment'");
  AlignmentOptions options;
  const std::string where = path + ": alignment.rotation_tolerance";
  if (!node["rotation_tolerance"]) throw Error(ErrorCode::kConfig, where, "missing");
  try {
    options.rotation_tolerance = node["rotation_tolerance"].as<double>();
  } catch (const YAML::Exception&) {
    throw Error(ErrorCode::kConfig, where, "not a number");
  }
  if (!(options.rotation_tolerance > 0.0 && options.rotation_tolerance < 0.1)) {
    throw Error(ErrorCode::kConfig, where, "must be in (0, 0.1)");
  }
  return options;
}

}  // namespace pls4d::alignment
