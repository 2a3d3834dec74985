#include "pls4d/core/paths.hpp"

#include <cstdlib>

namespace pls4d {

std::string defaultConfigDir() {
  if (const char* env = std::getenv("PLS4D_CONFIG_DIR"); env != nullptr && *env != '\0') return env;
  return PLS4D_DEFAULT_CONFIG_DIR;
}

std::string configPath(const std::string& relative) { return defaultConfigDir() + "/" + relative; }

}  // namespace pls4d
