#include "pls4d/alignment/alignment_options.hpp"

#include "pls4d/core/yaml_section.hpp"

namespace pls4d::alignment {

AlignmentOptions loadAlignmentOptions(const std::string& path) {
  // volume.yaml also holds section `volume` (read by libs/volume): only this section is checked.
  yaml::YamlSection s = yaml::YamlSection::topLevel(yaml::loadYamlFile(path, "configuration"), path).section("alignment");
  AlignmentOptions options;
  options.rotation_tolerance = s.get<double>("rotation_tolerance");
  if (!(options.rotation_tolerance > 0.0 && options.rotation_tolerance < 0.1)) {
    throw Error(ErrorCode::kConfig, s.where("rotation_tolerance"), "must be in (0, 0.1)");
  }
  options.min_range = s.get<double>("min_range");
  options.max_range = s.get<double>("max_range");
  if (!(options.min_range >= 0.0)) throw Error(ErrorCode::kConfig, s.where("min_range"), "must be >= 0");
  if (!(options.max_range > options.min_range && options.max_range <= 1000.0)) {
    throw Error(ErrorCode::kConfig, s.where("max_range"), "must be in (min_range, 1000] m");
  }
  s.rejectUnknown();
  return options;
}

}  // namespace pls4d::alignment
