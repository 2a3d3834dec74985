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
  s.rejectUnknown();
  return options;
}

}  // namespace pls4d::alignment
