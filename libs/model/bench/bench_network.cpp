// bench_network: inference time of a shipped architecture (default cpu_small) on a real-sized
// 4-scan volume: the current SemanticKITTI scan whole plus 10% of each of the 3 previous scans,
// all in world coordinates (as the reference's test-time volume). Times the pyramid build, the
// network forward and the whole PanopticNetwork::infer call; prints medians as a table and, as
// its last line, JSON (also written to --json FILE).
#include <torch/torch.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <random>
#include <regex>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include "pls4d/core/paths.hpp"
#include "pls4d/kitti/sequence.hpp"
#include "pls4d/model/blas_kernels.hpp"
#include "pls4d/model/checkpoint.hpp"
#include "pls4d/model/inference.hpp"
#include "pls4d/model/runtime.hpp"

namespace {

using namespace pls4d;
using Clock = std::chrono::steady_clock;

struct Args {
  std::string dataset = PLS4D_MINI_DATASET_DIR;
  std::string sequence = "00";
  int frame = 3;
  std::vector<std::string> models = {"cpu_small"};
  int threads = 2;
  int repeats = 5;
  std::string json;
  double first_grid = 0.0;  // > 0: overrides every model's first_grid (the size/speed trade-off)
  int first_features = 0;   // > 0: overrides every model's first_features
};

// Flags with CLI11, as the project's binaries take them. An exit code where the program should
// stop (--help, a bad flag), nothing otherwise.
std::optional<int> parse(int argc, char** argv, Args& a) {
  CLI::App app{"bench_network: inference time of the panoptic network on a real 4-scan volume (medians)"};
  app.add_option("--dataset", a.dataset, "SemanticKITTI root")->capture_default_str();
  app.add_option("--sequence", a.sequence, "sequence")->capture_default_str();
  app.add_option("--frame", a.frame, "current frame")->check(CLI::Range(3, 1 << 30))->capture_default_str();
  app.add_option("--model", a.models, "config/model/NAME.yaml; repeatable")->capture_default_str();
  app.add_option("--threads", a.threads, "torch/BLAS and neighbour threads")->check(CLI::Range(1, 256))->capture_default_str();
  app.add_option("--repeats", a.repeats, "timed runs after one warm-up")->check(CLI::Range(1, 10000))->capture_default_str();
  app.add_option("--first-grid", a.first_grid, "override the models' first_grid (m): what a coarser level 0 costs")
      ->check(CLI::PositiveNumber);
  app.add_option("--first-features", a.first_features, "override the models' first_features (widths double per level)")
      ->check(CLI::Range(1, 4096));
  app.add_option("--json", a.json, "also write the JSON there");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  return std::nullopt;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

double ms(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); }

// Current scan whole, 10% of each past scan (uniform here: the bench times the network, not the
// sampler), world coordinates; z feature in the current sensor frame.
model::NetworkInput realVolume(const Args& args, std::size_t& current_points) {
  const auto seq = kitti::Sequence::open(std::filesystem::path(args.dataset) / "sequences" / args.sequence);
  model::NetworkInput in;
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  const auto world_to_current = seq.pose(static_cast<std::size_t>(args.frame)).inverse();
  for (int o = 0; o < 4; ++o) {
    const auto f = static_cast<std::size_t>(args.frame - o);
    const auto cloud = seq.scan(f);
    const auto& pose = seq.pose(f);
    if (o == 0) current_points = cloud.size();
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      if (o > 0 && u(rng) >= 0.1f) continue;
      const Eigen::Vector3d w = pose * cloud.xyz(i).cast<double>();
      in.xyzt.insert(in.xyzt.end(), {static_cast<float>(w.x()), static_cast<float>(w.y()), static_cast<float>(w.z()),
                                     static_cast<float>(o)});
      in.sensor_z.push_back(static_cast<float>((world_to_current * w).z()));
    }
  }
  return in;
}

}  // namespace

int main(int argc, char** argv) {
  pls4d::model::useFastTensorRuntime(argv);
  Args args;
  if (const auto code = parse(argc, argv, args)) return *code;
  model::configureRuntime(args.threads);
  std::size_t current = 0;
  model::NetworkInput input;
  try {
    input = realVolume(args, current);
  } catch (const std::exception& e) {
    std::cerr << "cannot build the volume: " << e.what() << "\n";
    return 2;
  }
  nlohmann::json j;
  j["volume_points"] = input.size();
  j["current_scan_points"] = current;
  j["threads"] = args.threads;
  if (args.first_grid > 0.0) j["first_grid"] = args.first_grid;
  if (args.first_features > 0) j["first_features"] = args.first_features;
  std::cout << "volume: " << input.size() << " points (current scan " << current << "), " << args.threads
            << " threads, medians of " << args.repeats << "\n";
  std::cout << "model         params  level0   pyramid_ms  forward_ms  infer_ms\n";
  const auto tmp = std::filesystem::temp_directory_path() / ("bench_network_" + std::to_string(::getpid()) + ".pt");
  for (const auto& name : args.models) {
    torch::manual_seed(0);
    // Overrides go into the YAML text, which the checkpoint stores and the loader parses.
    std::string yaml = model::loadShippedArchitecture(name).yaml_text;
    if (args.first_grid > 0.0)
      yaml = std::regex_replace(yaml, std::regex("first_grid:[^#\n]*"), "first_grid: " + std::to_string(args.first_grid) + " ");
    if (args.first_features > 0)
      yaml = std::regex_replace(yaml, std::regex("first_features:[^#\n]*"),
                                "first_features: " + std::to_string(args.first_features) + " ");
    model::PanopticNet net(model::parseArchitecture(yaml, name + " (bench_network overrides)"));
    model::saveCheckpoint(tmp.string(), net);
    int64_t params = 0;
    for (const auto& p : net->parameters()) params += p.numel();
    const auto infer_net = model::PanopticNetwork::load(tmp.string(), model::InferenceOptions{args.threads, "cpu", true});
    // Pieces, timed on their own: pyramid build and forward on the built pyramid.
    std::vector<Eigen::Vector3f> pts(input.size());
    for (std::size_t i = 0; i < pts.size(); ++i)
      pts[i] = Eigen::Vector3f(input.xyzt[4 * i] - input.xyzt[0], input.xyzt[4 * i + 1] - input.xyzt[1],
                               input.xyzt[4 * i + 2] - input.xyzt[2]);
    const auto popt = model::pyramidOptions(net->architecture(), true, args.threads);
    std::vector<double> tp, tf, ti;
    std::size_t level0 = 0;
    net->eval();
    for (int r = 0; r <= args.repeats; ++r) {
      const auto t0 = Clock::now();
      const auto pyr = model::buildPointPyramid(pts, popt);
      const auto t1 = Clock::now();
      level0 = pyr.levels[0].size();
      const auto pt = model::toTensors(pyr);
      auto feats = torch::ones({static_cast<int64_t>(level0), 2});
      const auto t2 = Clock::now();
      {
        torch::InferenceMode guard;
        net->forward(pt, feats);
      }
      const auto t3 = Clock::now();
      infer_net.infer(input);
      const auto t4 = Clock::now();
      if (r == 0) continue;  // warm-up
      tp.push_back(ms(t0, t1));
      tf.push_back(ms(t2, t3));
      ti.push_back(ms(t3, t4));
    }
    nlohmann::json m{{"model", name},         {"parameters", params},         {"level0_points", level0},
                     {"pyramid_ms", median(tp)}, {"forward_ms", median(tf)}, {"infer_ms", median(ti)}};
    j["models"].push_back(m);
    std::printf("%-12s %8lld %7zu %12.1f %11.1f %9.1f\n", name.c_str(), static_cast<long long>(params), level0,
                median(tp), median(tf), median(ti));
  }
  std::filesystem::remove(tmp);
  if (!args.json.empty()) std::ofstream(args.json) << j.dump(2) << "\n";
  std::cout << j.dump() << "\n";
  return 0;
}
