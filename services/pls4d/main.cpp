// pls4d: one binary, one subcommand per job (synth, eval, train, run).
#include <vector>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "commands.hpp"
#include "pls4d/core/error.hpp"
#include "pls4d/model/blas_kernels.hpp"

int main(int argc, char** argv) {
  pls4d::model::useFastBlasKernels(argv);  // before anything else: it may re-execute the process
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
