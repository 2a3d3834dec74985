// pls4d: one command, one subcommand per job. synth and eval run in this process, which does
// not link LibTorch (a few ms and MB to start); train and run need the network, so for them
// this process becomes pls4d-network, beside it in the same folder (execv, same arguments).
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

bool runsTheNetwork(const std::string& subcommand) { return subcommand == "train" || subcommand == "run"; }

// Returns only when the exec failed.
int becomeNetworkBinary(char** argv) {
  std::error_code ec;
  const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
  const auto path = (ec ? std::filesystem::path(argv[0]) : self).parent_path() / "pls4d-network";
  std::string arg0 = path.string();
  argv[0] = arg0.data();
  ::execv(arg0.c_str(), argv);
  spdlog::error("pls4d {}: cannot run {}: {} (train and run need the network binary beside pls4d)", argv[1], arg0,
                std::strerror(errno));
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1 && runsTheNetwork(argv[1])) return becomeNetworkBinary(argv);
  CLI::App app{"pls4d: 4D panoptic LiDAR segmentation (Aygun, Osep et al., CVPR 2021)"};
  app.require_subcommand(1);
  const std::vector<pls4d::cli::Command> commands = {
      pls4d::cli::addSynthCommand(app),
      pls4d::cli::addEvalCommand(app),
  };
  // Listed for --help; `pls4d train|run ...` never reaches the parser (see above).
  app.add_subcommand("train", "Train the panoptic network (runs pls4d-network train; see pls4d train --help)");
  app.add_subcommand("run", "Run the whole 4D panoptic pipeline in one process (runs pls4d-network run)");
  return pls4d::cli::runCommands(app, commands, argc, argv);
}
