#include "pls4d/testing/node_tools.hpp"

#include <unistd.h>

#include <filesystem>
#include <sstream>

namespace pls4d::testing {

std::string nodeExecutable() {
  if (::access("/usr/bin/node", X_OK) == 0) return "/usr/bin/node";
  const char* path = std::getenv("PATH");
  std::istringstream dirs(path != nullptr ? path : "");
  for (std::string dir; std::getline(dirs, dir, ':');) {
    const std::string candidate = dir + "/node";
    if (!dir.empty() && ::access(candidate.c_str(), X_OK) == 0) return candidate;
  }
  return {};
}

std::string nodeToolsDir() { return (std::filesystem::path(PLS4D_SOURCE_DIR) / "tests" / "node").string(); }

std::optional<std::string> nodeToolsMissing() {
  if (nodeExecutable().empty()) return std::string("node is not installed (not /usr/bin/node, not on PATH)");
  const std::filesystem::path modules = std::filesystem::path(nodeToolsDir()) / "node_modules";
  for (const char* package : {"@mcap/core", "@foxglove/rosmsg", "@foxglove/rosmsg2-serialization",
                              "@foxglove/rosmsg-msgs-common", "@foxglove/crc", "pngjs"})
    if (!std::filesystem::exists(modules / package / "package.json"))
      return std::string(package) + " is not installed in " + modules.string();
  return std::nullopt;
}

}  // namespace pls4d::testing
