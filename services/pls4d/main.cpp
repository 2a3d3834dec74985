// pls4d: one binary, one subcommand per job (synth, eval, train, run).
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "commands.hpp"
#include "pls4d/core/error.hpp"
#include "pls4d/model/blas_kernels.hpp"

int main(int argc, char** argv) {
  // Before anything else, and only for the subcommands that run tensors: it may re-execute the
  // process (about 0.8 s, the cost of loading libtorch again).
  if (argc > 1 && (std::string(argv[1]) == "train" || std::string(argv[1]) == "run")) {
    pls4d::model::useFastBlasKernels(argv);
  }
  CLI::App app{"pls4d: 4D panoptic LiDAR segmentation (Aygun, Osep et al., CVPR 2021)"};
  app.require_subcommand(1);
  const std::vector<pls4d::cli::Command> commands = {
      pls4d::cli::addSynthCommand(app),
      pls4d::cli::addEvalCommand(app),
      pls4d::cli::addTrainCommand(app),
      pls4d::cli::addRunCommand(app),
  };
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
