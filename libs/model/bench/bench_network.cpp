// bench_network: inference time of a shipped architecture (default cpu_small) on a real-sized
// 4-scan volume: the current SemanticKITTI scan whole plus 10% of each of the 3 previous scans,
// all in world coordinates (as the reference's test-time volume). Times the pyramid build, the
// network forward and the whole PanopticNetwork::infer call; prints medians as a table and, as
// its last line, JSON (also written to --json FILE). `infer` runs the embedding heads on the thing
// voxels alone (the default), `infer_all_heads` on every voxel, interleaved with it: with
// --checkpoint (trained weights, so that the share of thing voxels is a real one) their ratio is
// what running the heads where they are read saves.
#include <torch/torch.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <regex>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include "bench_volume_input.hpp"
#include "pls4d/core/paths.hpp"
#include "pls4d/model/blas_kernels.hpp"
#include "pls4d/model/checkpoint.hpp"
#include "pls4d/model/inference.hpp"
#include "pls4d/model/runtime.hpp"

namespace {

using namespace pls4d;
using Clock = std::chrono::steady_clock;

struct Args : bench::VolumeArgs {
  std::vector<std::string> models;  // none and no --checkpoint: cpu_small
  double first_grid = 0.0;  // > 0: overrides every model's first_grid (the size/speed trade-off)
  int first_features = 0;   // > 0: overrides every model's first_features
  std::vector<std::string> checkpoints;  // trained models, timed besides (or instead of) --model
  std::string upsample = "parent";       // the decoder's upsampling (pipeline.yaml upsample)
};

// Flags with CLI11, as the project's binaries take them.
std::optional<int> parse(int argc, char** argv, Args& a) {
  CLI::App app{"bench_network: inference time of the panoptic network on a real 4-scan volume (medians)"};
  bench::addVolumeOptions(app, a, "timed runs after one warm-up");
  app.add_option("--model", a.models, "config/model/NAME.yaml, untrained weights; repeatable (default: cpu_small unless --checkpoint)");
  app.add_option("--checkpoint", a.checkpoints, "a trained model (.pt) to time with its own weights; repeatable")
      ->check(CLI::ExistingFile);
  app.add_option("--first-grid", a.first_grid, "override the models' first_grid (m): what a coarser level 0 costs")
      ->check(CLI::PositiveNumber);
  app.add_option("--first-features", a.first_features, "override the models' first_features (widths double per level)")
      ->check(CLI::Range(1, 4096));
  app.add_option("--upsample", a.upsample, "the decoder's upsampling, as pipeline.yaml's upsample")
      ->check(CLI::IsMember({"nearest", "parent"}))
      ->capture_default_str();
  return bench::parseFlags(app, argc, argv);
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

double ms(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); }

}  // namespace

int main(int argc, char** argv) {
  pls4d::model::useFastTensorRuntime(argv);
  Args args;
  if (const auto code = parse(argc, argv, args)) return *code;
  model::configureRuntime(args.threads);
  std::size_t current = 0;
  model::NetworkInput input;
  try {
    input = bench::realVolume(args, current);
  } catch (const std::exception& e) {
    std::cerr << "cannot build the volume: " << e.what() << "\n";
    return 2;
  }
  nlohmann::json j;
  j["volume_points"] = input.size();
  j["current_scan_points"] = current;
  j["threads"] = args.threads;
  j["upsample"] = args.upsample;
  if (args.first_grid > 0.0) j["first_grid"] = args.first_grid;
  if (args.first_features > 0) j["first_features"] = args.first_features;
  std::cout << "volume: " << input.size() << " points (current scan " << current << "), " << args.threads
            << " threads, medians of " << args.repeats << "\n";
  std::cout << "model         params  level0   pyramid_ms  forward_ms  infer_ms  infer_all_heads_ms\n";
  const auto tmp = std::filesystem::temp_directory_path() / ("bench_network_" + std::to_string(::getpid()) + ".pt");
  // --model NAME: untrained weights of that architecture; --checkpoint FILE: a trained model.
  std::vector<std::pair<std::string, bool>> runs;
  for (const auto& m : args.models) runs.emplace_back(m, false);
  for (const auto& c : args.checkpoints) runs.emplace_back(c, true);
  if (runs.empty()) runs.emplace_back("cpu_small", false);
  for (const auto& [name, trained] : runs) {
    torch::manual_seed(0);
    std::string file = name;
    model::PanopticNet net{nullptr};
    if (trained) {
      net = model::loadCheckpoint(name);
    } else {
      // Overrides go into the YAML text, which the checkpoint stores and the loader parses.
      std::string yaml = model::loadShippedArchitecture(name).yaml_text;
      if (args.first_grid > 0.0)
        yaml = std::regex_replace(yaml, std::regex("first_grid:[^#\n]*"), "first_grid: " + std::to_string(args.first_grid) + " ");
      if (args.first_features > 0)
        yaml = std::regex_replace(yaml, std::regex("first_features:[^#\n]*"),
                                  "first_features: " + std::to_string(args.first_features) + " ");
      net = model::PanopticNet(model::parseArchitecture(yaml, name + " (bench_network overrides)"));
      model::saveCheckpoint(tmp.string(), net);
      file = tmp.string();
    }
    int64_t params = 0;
    for (const auto& p : net->parameters()) params += p.numel();
    const auto load = [&](bool on_things) {
      model::InferenceOptions o;
      o.threads = args.threads;
      o.embedding_heads_on_things = on_things;
      o.upsample_to_parent = args.upsample == "parent";
      return model::PanopticNetwork::load(file, o);
    };
    const auto infer_net = load(true);
    const auto infer_all = load(false);
    // Pieces, timed on their own: pyramid build and forward on the built pyramid.
    const auto pts = bench::relativePoints(input);
    auto popt = model::pyramidOptions(net->architecture(), true, args.threads);
    popt.upsample = args.upsample == "parent" ? model::Upsample::kParent : model::Upsample::kNearest;
    std::vector<double> tp, tf, ti, ta;
    std::size_t level0 = 0;
    net->eval();
    net->foldBatchNorm();  // as PanopticNetwork::load does
    for (int r = 0; r <= args.repeats; ++r) {
      const auto t0 = Clock::now();
      const auto pyr = model::buildPointPyramid(pts, popt);
      const auto t1 = Clock::now();
      level0 = pyr.levels[0].size();
      const auto pt = model::toTensors(pyr);
      auto feats = torch::ones({static_cast<int64_t>(level0), net->architecture().in_features});  // the timing does not depend on the values
      const auto t2 = Clock::now();
      {
        torch::InferenceMode guard;
        net->forward(pt, feats);
      }
      const auto t3 = Clock::now();
      // The two inference modes alternate which goes first, so neither always finds the caches warm.
      double t_things = 0.0, t_all = 0.0;
      for (int k = 0; k < 2; ++k) {
        const bool things_now = (r + k) % 2 == 0;
        const auto a0 = Clock::now();
        (things_now ? infer_net : infer_all).infer(input);
        (things_now ? t_things : t_all) = ms(a0, Clock::now());
      }
      if (r == 0) continue;  // warm-up
      tp.push_back(ms(t0, t1));
      tf.push_back(ms(t2, t3));
      ti.push_back(t_things);
      ta.push_back(t_all);
    }
    nlohmann::json m{{"model", name},
                     {"trained", trained},
                     {"parameters", params},
                     {"level0_points", level0},
                     {"pyramid_ms", median(tp)},
                     {"forward_ms", median(tf)},
                     {"infer_ms", median(ti)},
                     {"infer_all_heads_ms", median(ta)}};
    j["models"].push_back(m);
    const std::string label = trained ? std::filesystem::path(name).stem().string() : name;
    std::printf("%-12s %8lld %7zu %12.1f %11.1f %9.1f %19.1f\n", label.c_str(), static_cast<long long>(params), level0,
                median(tp), median(tf), median(ti), median(ta));
  }
  std::filesystem::remove(tmp);
  if (!args.json.empty()) std::ofstream(args.json) << j.dump(2) << "\n";
  std::cout << j.dump() << "\n";
  return 0;
}
