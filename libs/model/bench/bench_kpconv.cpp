// bench_kpconv: fused vs naive KPConv (forward, forward+backward) and point pyramid build time.
// Prints medians as a table and, as its last line, JSON (also written to --json FILE).
#include <torch/torch.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <iostream>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

#include "pls4d/model/blas_kernels.hpp"
#include "pls4d/model/kernel_points.hpp"
#include "pls4d/model/kpconv_op.hpp"
#include "pls4d/model/point_pyramid.hpp"
#include "pls4d/model/runtime.hpp"

namespace {

using pls4d::model::PyramidOptions;

struct Args {
  int threads = 2;
  int64_t n = 30000, h = 32, k = 15, cin = 64, cout = 64;
  int repeats = 7;
  int64_t volume_points = 150000;
  std::vector<std::string> scans;
  std::string json;
};

void usage() {
  std::cout << "bench_kpconv [options]\n"
               "  Times the fused KPConv operator against the naive gather formulation (same\n"
               "  process, interleaved runs, medians), with the points in random order and in the\n"
               "  pyramid's spatial order, and the point pyramid build of a 4-scan volume.\n"
               "  --threads T        torch/BLAS and neighbour-search threads (2)\n"
               "  --n N              points (queries = supports) (30000)\n"
               "  --h H              neighbours per point (32)\n"
               "  --cin C --cout C   channels (64, 64)\n"
               "  --repeats R        timed runs per variant (7)\n"
               "  --volume-points P  synthetic lidar volume size for the pyramid (150000)\n"
               "  --scan FILE        KITTI .bin scan(s) to use as the pyramid volume instead (repeatable)\n"
               "  --json FILE        also write the JSON there\n"
               "  --help\n";
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : (v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]));
}

double millis(const std::function<void()>& fn) {
  const auto t0 = std::chrono::steady_clock::now();
  fn();
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// Synthetic lidar-like volume: 64 beams on a ground plane (density falls with range) plus
// upright cylinders, so that neighbourhoods vary as in real scans.
std::vector<Eigen::Vector3f> syntheticVolume(int64_t count, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::vector<Eigen::Vector3f> pts;
  pts.reserve(static_cast<std::size_t>(count));
  for (int64_t i = 0; i < count; ++i) {
    const float az = 6.2831853f * u(rng);
    if (i % 5 == 0) {  // objects: cylinders of radius 0.5 m at 8-30 m
      const float cx = 8.0f + 22.0f * std::floor(u(rng) * 12.0f) / 12.0f;
      pts.emplace_back(cx * std::cos(std::floor(az * 4) / 4) + 0.5f * std::cos(az),
                       cx * std::sin(std::floor(az * 4) / 4) + 0.5f * std::sin(az), -1.73f + 2.0f * u(rng));
    } else {
      const float elevation = 0.035f + 0.4f * std::floor(u(rng) * 48.0f) / 48.0f;
      const float range = std::min(50.0f, 1.73f / std::tan(elevation));
      pts.emplace_back(range * std::cos(az), range * std::sin(az), -1.73f + 0.02f * (u(rng) - 0.5f));
    }
  }
  return pts;
}

std::vector<Eigen::Vector3f> readScans(const std::vector<std::string>& files) {
  std::vector<Eigen::Vector3f> pts;
  for (const auto& file : files) {
    std::ifstream in(file, std::ios::binary);
    float v[4];
    while (in.read(reinterpret_cast<char*>(v), sizeof(v))) pts.emplace_back(v[0], v[1], v[2]);
  }
  return pts;
}

}  // namespace

int main(int argc, char** argv) {
  pls4d::model::useFastTensorRuntime(argv);
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::cerr << arg << " needs a value\n";
        std::exit(2);
      }
      return argv[++i];
    };
    if (arg == "--help" || arg == "-h") {
      usage();
      return 0;
    } else if (arg == "--threads") {
      a.threads = std::stoi(next());
    } else if (arg == "--n") {
      a.n = std::stoll(next());
    } else if (arg == "--h") {
      a.h = std::stoll(next());
    } else if (arg == "--cin") {
      a.cin = std::stoll(next());
    } else if (arg == "--cout") {
      a.cout = std::stoll(next());
    } else if (arg == "--repeats") {
      a.repeats = std::stoi(next());
    } else if (arg == "--volume-points") {
      a.volume_points = std::stoll(next());
    } else if (arg == "--scan") {
      a.scans.push_back(next());
    } else if (arg == "--json") {
      a.json = next();
    } else {
      std::cerr << "unknown option " << arg << "\n";
      usage();
      return 2;
    }
  }
  pls4d::model::configureRuntime(a.threads);

  // Operator problem: uniform points at a density giving >= H neighbours within the conv radius
  // (grid 0.06 m: radius 0.15 m, extent 0.072 m, kernel radius 0.66 x radius), as in level 0.
  // Measured twice: in random order, and in the spatial order the pyramid gives every level.
  const float grid = 0.06f, radius = 2.5f * grid;
  const double extent = 1.2 * grid;
  const double side = std::cbrt(static_cast<double>(a.n) * (4.0 / 3.0 * M_PI * radius * radius * radius) /
                                static_cast<double>(a.h) / 1.2);
  torch::manual_seed(0);
  const torch::Tensor random_support = torch::rand({a.n, 3}) * side;
  const auto kp = pls4d::model::rigidKernelPoints(static_cast<int>(a.k), 0.66f * radius, 1);
  const torch::Tensor kernel = torch::from_blob(const_cast<Eigen::Vector3f*>(kp.data()), {a.k, 3}).clone();
  const torch::Tensor features = torch::randn({a.n, a.cin});
  const torch::Tensor weights = torch::randn({a.k, a.cin, a.cout}) * 0.1;
  const torch::Tensor grad_out = torch::randn({a.n, a.cout});
  // The one dense GEMM [N, K*Cin] x [K*Cin, Cout] that any formulation has to do, through
  // torch::mm (OpenBLAS); the fused operator does it block by block with oneDNN.
  const torch::Tensor dense_a = torch::randn({a.n, a.k * a.cin});
  const torch::Tensor dense_b = torch::randn({a.k * a.cin, a.cout});
  const double gflop = 2.0 * static_cast<double>(a.n * a.k * a.cin * a.cout) * 1e-9;
  const std::string blas_core = pls4d::model::loadedBlasCore();

  using Op = torch::Tensor (*)(const torch::Tensor&, const torch::Tensor&, const torch::Tensor&, const torch::Tensor&,
                               const torch::Tensor&, const torch::Tensor&, double);
  auto measure = [&](const std::string& order) {
    std::vector<Eigen::Vector3f> pts(static_cast<std::size_t>(a.n));
    const float* sp = random_support.data_ptr<float>();
    for (std::size_t i = 0; i < pts.size(); ++i) pts[i] = Eigen::Vector3f(sp[3 * i], sp[3 * i + 1], sp[3 * i + 2]);
    if (order == "spatial") {
      const auto perm = pls4d::model::spatialOrder(pts, grid);
      std::vector<Eigen::Vector3f> sorted(pts.size());
      for (std::size_t i = 0; i < perm.size(); ++i) sorted[i] = pts[perm[i]];
      pts = std::move(sorted);
    }
    const torch::Tensor support =
        torch::from_blob(pts.front().data(), {a.n, 3}, torch::kFloat).clone();
    PyramidOptions one_level;
    one_level.first_grid = grid;
    one_level.max_neighbors = {static_cast<int>(a.h)};
    one_level.subsample_input = false;
    one_level.threads = a.threads;
    auto level = pls4d::model::buildPointPyramid(pts, one_level).levels[0];
    const torch::Tensor neighbors = torch::from_blob(level.neighbors.data(), {a.n, a.h}, torch::kLong).clone();
    const double shadow_share = (neighbors == a.n).to(torch::kDouble).mean().item<double>();
    auto forward = [&](Op op) {
      torch::NoGradGuard guard;
      op(support, support, neighbors, features, kernel, weights, extent);
    };
    auto forward_backward = [&](Op op) {
      const auto f = features.clone().requires_grad_(true);
      const auto w = weights.clone().requires_grad_(true);
      op(support, support, neighbors, f, kernel, w, extent).backward(grad_out);
    };
    const double max_diff = [&] {
      torch::NoGradGuard guard;
      return (pls4d::model::kpconv(support, support, neighbors, features, kernel, weights, extent) -
              pls4d::model::kpconvNaive(support, support, neighbors, features, kernel, weights, extent))
          .abs()
          .max()
          .item<double>();
    }();
    std::vector<double> tf, tn, tfb, tnb, tg;
    forward(pls4d::model::kpconv);  // warm-up
    forward(pls4d::model::kpconvNaive);
    for (int r = 0; r < a.repeats; ++r) {  // interleaved so that load changes hit both alike
      tf.push_back(millis([&] { forward(pls4d::model::kpconv); }));
      tn.push_back(millis([&] { forward(pls4d::model::kpconvNaive); }));
      tfb.push_back(millis([&] { forward_backward(pls4d::model::kpconv); }));
      tnb.push_back(millis([&] { forward_backward(pls4d::model::kpconvNaive); }));
      tg.push_back(millis([&] { torch::mm(dense_a, dense_b); }));
    }
    const double mf = median(tf), mn = median(tn), mfb = median(tfb), mnb = median(tnb), mg = median(tg);
    std::printf("KPConv N=%lld H=%lld K=%lld %lld->%lld, %d threads, %d runs, %s point order, OpenBLAS core %s "
                "(shadow share %.2f, max |fused-naive| %.2e)\n",
                static_cast<long long>(a.n), static_cast<long long>(a.h), static_cast<long long>(a.k),
                static_cast<long long>(a.cin), static_cast<long long>(a.cout), a.threads, a.repeats, order.c_str(),
                blas_core.empty() ? "none" : blas_core.c_str(), shadow_share, max_diff);
    std::printf("  %-18s %12s %12s %8s\n", "pass", "fused ms", "naive ms", "ratio");
    std::printf("  %-18s %12.1f %12.1f %7.1fx\n", "forward", mf, mn, mn / mf);
    std::printf("  %-18s %12.1f %12.1f %7.1fx\n", "forward+backward", mfb, mnb, mnb / mfb);
    std::printf("  %-18s %12.1f ms (%.0f GFLOP/s, torch::mm): fused forward = %.1fx of it\n", "one dense GEMM", mg,
                gflop / (mg * 1e-3), mf / mg);
    return nlohmann::json{{"order", order},
                          {"shadow_share", shadow_share},
                          {"max_abs_diff", max_diff},
                          {"forward_ms", {{"fused", mf}, {"naive", mn}, {"ratio", mn / mf}}},
                          {"forward_backward_ms", {{"fused", mfb}, {"naive", mnb}, {"ratio", mnb / mfb}}},
                          {"gemm_floor_ms", mg},
                          {"gemm_gflops", gflop / (mg * 1e-3)}};
  };
  nlohmann::json operators = nlohmann::json::array();
  for (const std::string order : {"random", "spatial"}) operators.push_back(measure(order));

  // Pyramid build of a 4-scan volume, reference (paper) and CPU (cpu_small) settings.
  const auto volume = a.scans.empty() ? syntheticVolume(a.volume_points, 7) : readScans(a.scans);
  PyramidOptions paper;
  paper.threads = a.threads;
  PyramidOptions cpu_small;
  cpu_small.first_grid = 0.15f;
  cpu_small.max_neighbors = {16, 16, 16, 16};
  cpu_small.threads = a.threads;
  nlohmann::json pyramids = nlohmann::json::array();
  for (const auto& [name, options] : {std::pair{"paper", paper}, std::pair{"cpu_small", cpu_small}}) {
    std::vector<double> times;
    pls4d::model::PointPyramid pyramid;
    for (int r = 0; r < std::max(3, a.repeats / 2); ++r) {
      times.push_back(millis([&] { pyramid = pls4d::model::buildPointPyramid(volume, options); }));
    }
    nlohmann::json sizes = nlohmann::json::array();
    for (const auto& l : pyramid.levels) sizes.push_back(l.size());
    pyramids.push_back({{"config", name}, {"build_ms", median(times)}, {"level_sizes", sizes}});
  }

  std::printf("Point pyramid of a %zu-point volume (%s)\n", volume.size(), a.scans.empty() ? "synthetic" : "scans");
  for (const auto& p : pyramids) {
    std::printf("  %-10s %8.1f ms  levels %s\n", p["config"].get<std::string>().c_str(), p["build_ms"].get<double>(),
                p["level_sizes"].dump().c_str());
  }
  const nlohmann::json out = {{"n", a.n},
                               {"h", a.h},
                               {"k", a.k},
                               {"cin", a.cin},
                               {"cout", a.cout},
                               {"threads", a.threads},
                               {"repeats", a.repeats},
                               {"blas_core", blas_core},
                               {"operator", operators},
                               {"volume_points", volume.size()},
                               {"pyramid", pyramids}};
  if (!a.json.empty()) std::ofstream(a.json) << out.dump(2) << "\n";
  std::cout << out.dump() << std::endl;
  return 0;
}
