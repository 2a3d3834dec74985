// pls4d-network: the subcommands of pls4d that run the network (train, run). Users call them as
// `pls4d train` / `pls4d run`; this binary is the only form of the CLI that links LibTorch.
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "commands.hpp"
#include "pls4d/model/blas_kernels.hpp"

int main(int argc, char** argv) {
  // Before anything else: it may re-execute the process (about 0.8 s, the cost of loading
  // libtorch again) with faster OpenBLAS kernels.
  pls4d::model::useFastTensorRuntime(argv);
  CLI::App app{"pls4d train | run: the network's subcommands of pls4d"};
  app.name("pls4d");  // users call it as pls4d train / pls4d run
  app.require_subcommand(1);
  const std::vector<pls4d::cli::Command> commands = {
      pls4d::cli::addTrainCommand(app),
      pls4d::cli::addRunCommand(app),
  };
  return pls4d::cli::runCommands(app, commands, argc, argv);
}
