#include <spdlog/spdlog.h>

#include "commands.hpp"
#include "pls4d/core/error.hpp"

namespace pls4d::cli {

int runCommands(CLI::App& app, const std::vector<Command>& commands, int argc, char** argv) {
  CLI11_PARSE(app, argc, argv);
  try {
    for (const auto& c : commands)
      if (c.app->parsed()) return c.run();
  } catch (const pls4d::Error& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
  return 1;
}

}  // namespace pls4d::cli
