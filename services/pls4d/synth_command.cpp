// pls4d synth: writes synthetic sequences in the SemanticKITTI layout (libs/synth).
#include <cstdio>

#include "commands.hpp"
#include "pls4d/core/label_config.hpp"
#include "pls4d/synth/generator.hpp"

namespace pls4d::cli {

Command addSynthCommand(CLI::App& parent) {
  struct Args {
    std::string out, config;
    int sequences = 1;
    int frames = 0;         // 0: the configuration's value
    std::uint64_t seed = 0;
    bool has_seed = false;
    int threads = 0;        // 0: the configuration's value
  };
  auto args = std::make_shared<Args>();
  CLI::App* app = parent.add_subcommand("synth", "Generate synthetic SemanticKITTI-layout sequences (deterministic from the seed)");
  app->add_option("--out", args->out, "dataset root; writes OUT/sequences/NN/...")->required();
  app->add_option("--sequences", args->sequences, "number of sequences (00, 01, ...)")->check(CLI::Range(1, 100));
  app->add_option("--frames", args->frames, "frames per sequence (default: config)")->check(CLI::PositiveNumber);
  app->add_option("--seed", args->seed, "seed; sequence i uses seed + i (default: config)")
      ->each([args](const std::string&) { args->has_seed = true; });
  app->add_option("--threads", args->threads, "ray-casting threads (default: config)")->check(CLI::Range(1, 256));
  app->add_option("--config", args->config, "synth YAML (default: config/synth.yaml)");

  Command cmd;
  cmd.app = app;
  cmd.run = [args]() {
    synth::SynthOptions o = args->config.empty() ? synth::loadDefaultSynthOptions() : synth::loadSynthOptions(args->config);
    if (args->frames > 0) o.frames = args->frames;
    if (args->has_seed) o.seed = args->seed;
    if (args->threads > 0) o.num_threads = args->threads;
    const auto summary = synth::writeDataset(args->out, o, args->sequences);
    std::printf("pls4d synth: wrote %s (seed %llu)\n%s", args->out.c_str(), static_cast<unsigned long long>(o.seed),
                summary.format(LabelConfig::loadDefault()).c_str());
    return 0;
  };
  return cmd;
}

}  // namespace pls4d::cli
