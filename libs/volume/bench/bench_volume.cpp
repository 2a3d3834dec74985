// bench_volume: size and build time of 4D volumes per strategy and tau (the paper's "Mem."
// column, Tab. 3), and grid subsampling time of one scan. Real SemanticKITTI frames when
// present (ground-truth objectness stands in for predictions), generated scans otherwise.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <time.h>

#include <nlohmann/json.hpp>

#include "pls4d/alignment/aligner.hpp"
#include "pls4d/core/label_config.hpp"
#include "pls4d/core/paths.hpp"
#include "pls4d/volume/grid_subsample.hpp"
#include "pls4d/volume/objectness_target.hpp"
#include "pls4d/volume/volume_builder.hpp"
#include "pls4d/volume/volume_options.hpp"
#include "pls4d/volume/weighted_sampling.hpp"
#ifdef PLS4D_VOLUME_HAVE_KITTI
#include "pls4d/kitti/sequence.hpp"
#endif

namespace {

using namespace pls4d;
using Clock = std::chrono::steady_clock;

struct Frames {
  std::string source;
  std::vector<alignment::AlignedScan> scans;
  std::vector<volume::ScanPredictions> predictions;
};

// Thread CPU time in ms: the machines are shared, so wall time mostly measures the neighbours.
double cpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n == 0 ? 0.0 : (n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]));
}

// Generated drive: ground ring, walls and a few cars, 120k points per scan, 1 m per frame.
Frames generated(std::size_t num_frames, const LabelConfig& config) {
  Frames f;
  f.source = "generated (120k points per scan)";
  alignment::Aligner aligner;
  volume::SplitMix64 rng(7);
  for (std::size_t k = 0; k < num_frames; ++k) {
    PointCloud cloud;
    std::vector<std::uint32_t> labels;
    const double x0 = static_cast<double>(k);
    for (int i = 0; i < 120000; ++i) {
      const double u = rng.uniform(), a = 2 * M_PI * rng.uniform();
      double x, y, z;
      std::uint32_t label;
      if (i % 10 == 0) {  // cars: 10% of the points on 8 boxes along the road, static in the world
        const int car = i / 10 % 8;
        x = -20.0 + 6.0 * car - x0 + 4.0 * u;
        y = (car % 2 ? 4.0 : -4.0) + 1.8 * rng.uniform();
        z = -1.7 + 1.5 * rng.uniform();
        label = encodeLabel(10, static_cast<std::uint32_t>(car + 1));
      } else if (i % 3 == 0) {  // buildings
        x = 80.0 * (u - 0.5) - x0;
        y = rng.uniform() < 0.5 ? 12.0 : -12.0;
        z = -1.7 + 8.0 * rng.uniform();
        label = 50;
      } else {  // road ring, denser near the sensor like a LiDAR
        const double r = 2.0 + 70.0 * u * u;
        x = r * std::cos(a);
        y = r * std::sin(a);
        z = -1.73;
        label = 40;
      }
      cloud.push_back(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z), 0.5f);
      labels.push_back(label);
    }
    Pose pose = Pose::Identity();
    pose.translation() = Eigen::Vector3d(x0, 0, 0);
    f.predictions.push_back(volume::groundTruthPredictions(cloud, labels, config, 1.0f));
    f.scans.push_back(aligner.align(FrameId{"gen", static_cast<FrameIndex>(k)}, cloud, pose, 0.1 * static_cast<double>(k)));
  }
  return f;
}

#ifdef PLS4D_VOLUME_HAVE_KITTI
Frames real(const std::filesystem::path& dir, const LabelConfig& config) {
  Frames f;
  const auto seq = kitti::Sequence::open(dir);
  f.source = "SemanticKITTI " + dir.string() + " (" + std::to_string(seq.size()) + " frames)";
  alignment::Aligner aligner;
  for (std::size_t i = 0; i < seq.size(); ++i) {
    const PointCloud cloud = seq.scan(i);
    const auto labels = seq.labels(i);
    f.predictions.push_back(volume::groundTruthPredictions(cloud, labels, config, 1.0f));
    f.scans.push_back(aligner.align(FrameId{seq.id(), static_cast<FrameIndex>(i)}, cloud, seq.pose(i), seq.stamp(i)));
  }
  return f;
}
#endif

void usage() {
  std::puts(
      "bench_volume [--json FILE] [--data DIR] [--reps N] [--generated]\n"
      "  Builds 4D volumes for each strategy (thing, importance, decay, stride) and tau in\n"
      "  {1, 2, 4, 6} and prints the volume size relative to the current scan before and after\n"
      "  grid subsampling (0.06 m) and the median build and subsampling times (thread CPU ms;\n"
      "  wall ms in the JSON); then the grid subsampling time of\n"
      "  one scan. DIR: a SemanticKITTI sequence folder (default: sequence 00 of\n"
      "  ../shared/data/semantickitti-mini); --generated forces generated scans.\n"
      "  Prints a table and, as its last line (or into FILE), JSON.");
}

}  // namespace

int main(int argc, char** argv) {
  std::string json_path;
  std::filesystem::path data = std::filesystem::path(PLS4D_SHARED_DATA_DIR) / "semantickitti-mini/sequences/00";
  int reps = 3;
  bool force_generated = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      usage();
      return 0;
    } else if (a == "--json" && i + 1 < argc) {
      json_path = argv[++i];
    } else if (a == "--data" && i + 1 < argc) {
      data = argv[++i];
    } else if (a == "--reps" && i + 1 < argc) {
      reps = std::max(1, std::atoi(argv[++i]));
    } else if (a == "--generated") {
      force_generated = true;
    } else {
      std::fprintf(stderr, "unknown argument %s\n", a.c_str());
      usage();
      return 2;
    }
  }

  try {
    const LabelConfig config = LabelConfig::loadDefault();
    Frames frames;
#ifdef PLS4D_VOLUME_HAVE_KITTI
    if (!force_generated && std::filesystem::exists(data)) frames = real(data, config);
#endif
    (void)force_generated;  // only read when the kitti readers are built in
    if (frames.scans.empty()) frames = generated(10, config);
    std::printf("bench_volume on %s\n", frames.source.c_str());

    volume::VolumeOptions base = volume::loadVolumeOptions(configPath("volume.yaml"));
    nlohmann::json out;
    out["source"] = frames.source;
    out["voxel_size"] = base.voxel_size;

    // Voxels of each single scan: the denominator of the "after subsampling" ratio.
    std::vector<std::size_t> single_voxels;
    for (const auto& s : frames.scans) {
      volume::GridInput in;
      in.xyz = s.world_points.data();
      in.count = s.size();
      in.xyz_stride = 4;
      single_voxels.push_back(volume::gridSubsample(in, base.voxel_size).size());
    }

    std::printf("\n%-10s %3s %9s %12s %12s %10s %12s\n", "strategy", "tau", "volumes", "mem(raw)", "mem(voxels)",
                "build ms", "grid ms");
    for (auto strategy : {volume::Strategy::kThing, volume::Strategy::kImportance, volume::Strategy::kDecay,
                          volume::Strategy::kStride}) {
      for (int tau : {1, 2, 4, 6}) {
        volume::VolumeOptions o = base;
        o.strategy = strategy;
        o.tau = tau;
        const volume::VolumeBuilder builder(o);
        std::vector<double> raw_ratio, vox_ratio, build_ms, grid_ms, build_wall;
        for (std::size_t cur = static_cast<std::size_t>(tau - 1); cur < frames.scans.size(); ++cur) {
          std::vector<volume::WindowScan> window;
          for (int k = 0; k < tau; ++k) {
            const std::size_t f = cur - static_cast<std::size_t>(k);
            window.push_back({&frames.scans[f], &frames.predictions[f], nullptr});
          }
          for (int r = 0; r < reps; ++r) {
            const auto w0 = Clock::now();
            const double c0 = cpuMs();
            const volume::Volume v = builder.build(window);
            const double c1 = cpuMs();
            const auto w1 = Clock::now();
            const volume::GridResult g = volume::subsampleVolume(v, o.voxel_size);
            const double c2 = cpuMs();
            build_ms.push_back(c1 - c0);
            build_wall.push_back(std::chrono::duration<double, std::milli>(w1 - w0).count());
            grid_ms.push_back(c2 - c1);
            if (r == 0) {
              raw_ratio.push_back(static_cast<double>(v.size()) / static_cast<double>(v.currentSize()));
              vox_ratio.push_back(static_cast<double>(g.size()) / static_cast<double>(single_voxels[cur]));
            }
          }
        }
        const double mr = median(raw_ratio), mv = median(vox_ratio), mb = median(build_ms), mg = median(grid_ms);
        std::printf("%-10s %3d %9zu %11.3fx %11.3fx %10.2f %12.2f\n", volume::toString(strategy), tau,
                    raw_ratio.size(), mr, mv, mb, mg);
        out["volumes"].push_back({{"strategy", volume::toString(strategy)},
                                  {"tau", tau},
                                  {"count", raw_ratio.size()},
                                  {"mem_raw", mr},
                                  {"mem_voxels", mv},
                                  {"build_cpu_ms_median", mb},
                                  {"build_wall_ms_median", median(build_wall)},
                                  {"grid_cpu_ms_median", mg}});
      }
    }

    // Grid subsampling of one scan (x, y, z of frame 0) at 0.06 m.
    const auto& s0 = frames.scans.front();
    volume::GridInput in;
    in.xyz = s0.world_points.data();
    in.count = s0.size();
    in.xyz_stride = 4;
    std::vector<double> ms, wall;
    std::size_t voxels = 0;
    for (int r = 0; r < 20; ++r) {
      const auto w0 = Clock::now();
      const double c0 = cpuMs();
      voxels = volume::gridSubsample(in, 0.06f).size();
      ms.push_back(cpuMs() - c0);
      wall.push_back(std::chrono::duration<double, std::milli>(Clock::now() - w0).count());
    }
    std::printf("\ngrid subsampling of one scan: %zu points -> %zu voxels at 0.06 m, median %.2f ms CPU "
                "(%.2f ms wall, 20 runs)\n",
                s0.size(), voxels, median(ms), median(wall));
    out["grid_single_scan"] = {
        {"points", s0.size()}, {"voxels", voxels}, {"cpu_ms_median", median(ms)}, {"wall_ms_median", median(wall)}};

    // Alignment of one scan (sensor -> origin-relative world, double math); timing only, so any
    // points and pose will do.
    {
      PointCloud sensor(s0.size());
      for (std::size_t i = 0; i < s0.size(); ++i) sensor.xyz(i) = s0.world_points.xyz(i);
      alignment::Aligner aligner;
      std::vector<double> align_ms;
      for (int r = 0; r < 20; ++r) {
        const double c0 = cpuMs();
        static_cast<void>(aligner.align(s0.id, sensor, s0.pose, s0.stamp));
        align_ms.push_back(cpuMs() - c0);
      }
      std::printf("alignment of one scan: %zu points, median %.2f ms CPU (20 runs)\n", s0.size(), median(align_ms));
      out["align_single_scan"] = {{"points", s0.size()}, {"cpu_ms_median", median(align_ms)}};
    }

    // Weighted sampling without replacement of 10% of one scan (Efraimidis-Spirakis).
    {
      const auto& obj = frames.predictions.front().objectness;
      std::vector<float> w(obj.size());
      for (std::size_t i = 0; i < w.size(); ++i) w[i] = obj[i] + 0.1f;
      std::vector<double> sample_ms;
      for (int r = 0; r < 20; ++r) {
        volume::SplitMix64 rng(static_cast<std::uint64_t>(r));
        const double c0 = cpuMs();
        static_cast<void>(volume::weightedSampleWithoutReplacement(w, w.size() / 10, rng));
        sample_ms.push_back(cpuMs() - c0);
      }
      std::printf("weighted sampling of 10%% of %zu points: median %.2f ms CPU (20 runs)\n", w.size(),
                  median(sample_ms));
      out["weighted_sampling_10pct"] = {{"points", w.size()}, {"cpu_ms_median", median(sample_ms)}};
    }

    if (json_path.empty()) {
      std::printf("%s\n", out.dump().c_str());
    } else {
      std::ofstream(json_path) << out.dump(2) << "\n";
      std::printf("JSON written to %s\n", json_path.c_str());
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_volume: %s\n", e.what());
    return 1;
  }
  return 0;
}
