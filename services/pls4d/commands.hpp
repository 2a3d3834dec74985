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

// One declaration per subcommand, in pipeline order.
Command addSynthCommand(CLI::App& parent);
Command addEvalCommand(CLI::App& parent);
Command addTrainCommand(CLI::App& parent);
Command addRunCommand(CLI::App& parent);

}  // namespace pls4d::cli
