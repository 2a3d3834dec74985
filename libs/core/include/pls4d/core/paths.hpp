#pragma once
#include <string>

namespace pls4d {

// Folder holding the shipped YAML configuration: $PLS4D_CONFIG_DIR if set, else the source
// tree's config/ (compiled in).
std::string defaultConfigDir();
// defaultConfigDir() + "/" + relative.
std::string configPath(const std::string& relative);

}  // namespace pls4d
