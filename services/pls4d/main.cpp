// pls4d: one command, one subcommand per job. synth, eval, render, plot-training and status run in
// this process, which links neither LibTorch nor PCL's I/O (a few ms and MB to start); train and run need the
// network and export needs PCL, so for them this process becomes pls4d-network or pls4d-pcl,
// beside it in the same folder (execv, same arguments).
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "commands.hpp"

namespace {

// The subcommands another binary runs, and why it is not this one.
struct ExternalCommand {
  const char* subcommand;
  const char* binary;
  const char* needs;
};
constexpr ExternalCommand kExternalCommands[] = {
    {"train", "pls4d-network", "the network"},
    {"run", "pls4d-network", "the network"},
    {"export", "pls4d-pcl", "PCL's I/O"},
};

const ExternalCommand* externalCommand(const std::string& subcommand) {
  for (const auto& c : kExternalCommands)
    if (subcommand == c.subcommand) return &c;
  return nullptr;
}

// Returns only when the exec failed.
int becomeBinary(const ExternalCommand& command, char** argv) {
  std::error_code ec;
  const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
  const auto path = (ec ? std::filesystem::path(argv[0]) : self).parent_path() / command.binary;
  std::string arg0 = path.string();
  argv[0] = arg0.data();
  ::execv(arg0.c_str(), argv);
  spdlog::error("pls4d {}: cannot run {}: {} ({} needs {}, in {} beside pls4d)", argv[1], arg0, std::strerror(errno),
                command.subcommand, command.needs, command.binary);
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  const ExternalCommand* external = argc > 1 ? externalCommand(argv[1]) : nullptr;
  if (external != nullptr) return becomeBinary(*external, argv);
  CLI::App app{"pls4d: 4D panoptic LiDAR segmentation (Aygun, Osep et al., CVPR 2021)"};
  app.require_subcommand(1);
  const std::vector<pls4d::cli::Command> commands = {
      pls4d::cli::addSynthCommand(app),
      pls4d::cli::addEvalCommand(app),
      pls4d::cli::addRenderCommand(app),
      pls4d::cli::addPlotTrainingCommand(app),
      pls4d::cli::addStatusCommand(app),
  };
  // Listed for --help; `pls4d train|run|export ...` never reaches the parser (see above).
  app.add_subcommand("train", "Train the panoptic network (runs pls4d-network train; see pls4d train --help)");
  app.add_subcommand("run", "Run the whole 4D panoptic pipeline in one process (runs pls4d-network run)");
  app.add_subcommand("export", "Write predictions as PCD or PLY point clouds, one per scan (runs pls4d-pcl export)");
  return pls4d::cli::runCommands(app, commands, argc, argv);
}
