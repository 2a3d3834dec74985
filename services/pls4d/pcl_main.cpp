// pls4d-pcl: the subcommands of pls4d that write PCL's file formats (export). Users call them as
// `pls4d export`; PCL's I/O library loads VTK and about 67 shared libraries, so only this binary
// links it and the light `pls4d` stays quick to start.
#include <vector>

#include <CLI/CLI.hpp>

#include "commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{"pls4d export: the PCL subcommands of pls4d"};
  app.name("pls4d");  // users call it as pls4d export
  app.require_subcommand(1);
  const std::vector<pls4d::cli::Command> commands = {
      pls4d::cli::addExportCommand(app),
  };
  return pls4d::cli::runCommands(app, commands, argc, argv);
}
