#pragma once
#include <functional>

#include <CLI/CLI.hpp>

namespace pls4d::cli {

// A registered subcommand and what runs it (returns the exit code). Each add*Command lives in
// its own *_command.cpp, keeps its options alive in the closure and only calls a library.
struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;
};

// One declaration per subcommand, in pipeline order. synth, eval, render, plot-training and status are in `pls4d`;
// train and run need the network and are in `pls4d-network`, which `pls4d train|run` becomes;
// export needs PCL's I/O and is in `pls4d-pcl`, which `pls4d export` becomes.
Command addSynthCommand(CLI::App& parent);
Command addEvalCommand(CLI::App& parent);
Command addRenderCommand(CLI::App& parent);
Command addPlotTrainingCommand(CLI::App& parent);
Command addTrainCommand(CLI::App& parent);
Command addRunCommand(CLI::App& parent);
Command addExportCommand(CLI::App& parent);
Command addStatusCommand(CLI::App& parent);

// Parses argv into the first of `commands` that matches and runs it; pls4d::Error -> exit 2.
int runCommands(CLI::App& app, const std::vector<Command>& commands, int argc, char** argv);

}  // namespace pls4d::cli
