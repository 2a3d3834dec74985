// bench_synth: speed of the synthetic LiDAR (scans/s for 1 and 2 threads, grid vs brute force).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "pls4d/synth/generator.hpp"
#include "pls4d/synth/ray_grid.hpp"

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }
double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"bench_synth: synthetic HDL-64E scans per second (1 and 2 threads) and the ray grid's speed-up"};
  int frames = 20;
  std::uint64_t seed = 7;
  int brute_rays = 4000;
  std::string json_path;
  app.add_option("--frames", frames, "scans per measurement")->check(CLI::PositiveNumber);
  app.add_option("--seed", seed, "scene seed");
  app.add_option("--brute-rays", brute_rays, "rays for the brute-force comparison")->check(CLI::PositiveNumber);
  app.add_option("--json", json_path, "also write the figures as JSON to this file");
  CLI11_PARSE(app, argc, argv);

  auto options = pls4d::synth::loadDefaultSynthOptions();
  options.seed = seed;
  options.frames = frames;
  nlohmann::json out;

  auto t0 = Clock::now();
  pls4d::synth::SequenceGenerator probe(options);
  const double scene_s = since(t0);
  out["scene_build_ms"] = scene_s * 1e3;
  out["primitives"] = probe.scene().numPrimitives();

  std::vector<std::size_t> points;
  for (int threads : {1, 2}) {
    options.num_threads = threads;
    pls4d::synth::SequenceGenerator gen(options);
    std::vector<double> ms, cpu_ms;
    points.clear();
    for (std::size_t i = 0; i < gen.size(); ++i) {
      t0 = Clock::now();
      const std::clock_t c0 = std::clock();  // process CPU time: the cores are shared, wall time is noisy
      const auto f = gen.frame(i);
      cpu_ms.push_back(1e3 * static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC);
      ms.push_back(since(t0) * 1e3);
      points.push_back(f.cloud.size());
    }
    const double med = median(ms);
    out["threads_" + std::to_string(threads)] = {
        {"median_ms_per_scan", med}, {"scans_per_s", 1e3 / med}, {"median_cpu_ms_per_scan", median(cpu_ms)}};
  }
  std::sort(points.begin(), points.end());
  out["points_per_scan"] = {{"min", points.front()}, {"median", points[points.size() / 2]}, {"max", points.back()}};
  out["speedup_2_threads"] = out["threads_1"]["median_ms_per_scan"].get<double>() /
                             out["threads_2"]["median_ms_per_scan"].get<double>();

  // Grid against testing every primitive, same rays (every k-th ray of frame 0).
  options.num_threads = 1;
  pls4d::synth::SequenceGenerator gen(options);
  pls4d::synth::LidarSimulator lidar(options);
  (void)lidar.scan(gen.scene(), 0.0, 1, 1);
  const auto& prims = lidar.lastPrimitives();
  pls4d::synth::RayGrid grid;
  const auto pose = gen.scene().sensorPose(0.0);
  const Eigen::Vector3f o = pose.translation().cast<float>();
  const Eigen::Matrix3f rot = pose.linear().cast<float>();
  grid.build(prims, o.head<2>(), static_cast<float>(options.sensor.max_range) + 1.0f, 1.0f);
  const int total_rays = options.sensor.num_beams * options.sensor.azimuth_steps;
  const int stride = std::max(1, total_rays / brute_rays);
  std::vector<Eigen::Vector3f> dirs;
  for (int r = 0; r < total_rays; r += stride)
    dirs.push_back(rot * lidar.direction(r / options.sensor.azimuth_steps, r % options.sensor.azimuth_steps));
  const auto max_range = static_cast<float>(options.sensor.max_range);
  int agree = 0;
  std::vector<int> grid_hits(dirs.size());
  t0 = Clock::now();
  for (std::size_t i = 0; i < dirs.size(); ++i) {
    float t;
    grid_hits[i] = grid.cast(o, dirs[i], max_range, t);
  }
  const double grid_us = since(t0) * 1e6 / static_cast<double>(dirs.size());
  t0 = Clock::now();
  for (std::size_t i = 0; i < dirs.size(); ++i) {
    float t;
    agree += pls4d::synth::castBruteForce(prims, o, dirs[i], max_range, t) == grid_hits[i];
  }
  const double brute_us = since(t0) * 1e6 / static_cast<double>(dirs.size());
  out["ray_us_grid"] = grid_us;
  out["ray_us_brute_force"] = brute_us;
  out["grid_speedup"] = brute_us / grid_us;
  out["grid_agrees_with_brute_force"] = static_cast<double>(agree) / static_cast<double>(dirs.size());

  std::printf("bench_synth: %d scans of %d x %d rays, seed %llu, %zu primitives (scene built in %.0f ms)\n", frames,
              options.sensor.num_beams, options.sensor.azimuth_steps, static_cast<unsigned long long>(seed),
              probe.scene().numPrimitives(), scene_s * 1e3);
  std::printf("  %-34s %10s %10s\n", "measure", "median", "unit");
  for (int threads : {1, 2}) {
    const auto& j = out["threads_" + std::to_string(threads)];
    std::printf("  %-34s %10.1f %10s\n", ("scan, " + std::to_string(threads) + " thread(s)").c_str(),
                j["median_ms_per_scan"].get<double>(), "ms");
    std::printf("  %-34s %10.1f %10s\n", ("throughput, " + std::to_string(threads) + " thread(s)").c_str(),
                j["scans_per_s"].get<double>(), "scans/s");
    std::printf("  %-34s %10.1f %10s\n", ("CPU time per scan, " + std::to_string(threads) + " thread(s)").c_str(),
                j["median_cpu_ms_per_scan"].get<double>(), "ms");
  }
  std::printf("  %-34s %10.2f %10s\n", "2 threads vs 1", out["speedup_2_threads"].get<double>(), "x");
  std::printf("  %-34s %10zu %10s\n", "points per scan (median)", points[points.size() / 2], "points");
  std::printf("  %-34s %10.2f %10s\n", "ray cast, grid", grid_us, "us/ray");
  std::printf("  %-34s %10.2f %10s\n", "ray cast, brute force", brute_us, "us/ray");
  std::printf("  %-34s %10.1f %10s\n", "grid vs brute force", brute_us / grid_us, "x");
  std::printf("  %-34s %10.4f %10s\n", "grid hit == brute-force hit", out["grid_agrees_with_brute_force"].get<double>(),
              "share");
  if (!json_path.empty()) std::ofstream(json_path) << out.dump(2) << "\n";
  std::printf("%s\n", out.dump().c_str());
  return 0;
}
