#pragma once
// What bench_network and bench_pyramid share: their flags for the volume and the run, and the
// real-sized 4-scan volume they time (the current SemanticKITTI scan whole plus 10% of each of
// the 3 previous scans, in world coordinates, as the reference's test-time volume). Header only:
// bench_pyramid is torch-free, bench_network is not.
#include <CLI/CLI.hpp>
#include <Eigen/Core>
#include <cstddef>
#include <filesystem>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "pls4d/kitti/sequence.hpp"
#include "pls4d/model/network_io.hpp"

namespace pls4d::bench {

struct VolumeArgs {
  std::string dataset = PLS4D_MINI_DATASET_DIR;
  std::string sequence = "00";
  int frame = 3;
  int threads = 2;
  int repeats = 5;
  std::string json;
};

inline void addVolumeOptions(CLI::App& app, VolumeArgs& a, const std::string& repeats_help) {
  app.add_option("--dataset", a.dataset, "SemanticKITTI root")->capture_default_str();
  app.add_option("--sequence", a.sequence, "sequence")->capture_default_str();
  app.add_option("--frame", a.frame, "current frame")->check(CLI::Range(3, 1 << 30))->capture_default_str();
  app.add_option("--threads", a.threads, "threads")->check(CLI::Range(1, 256))->capture_default_str();
  app.add_option("--repeats", a.repeats, repeats_help)->check(CLI::Range(1, 10000))->capture_default_str();
  app.add_option("--json", a.json, "also write the JSON there");
}

// The exit code where the bench should stop (--help, a bad flag), nothing otherwise.
inline std::optional<int> parseFlags(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  return std::nullopt;
}

// Uniform 10% of each past scan (the benches time the network, not the sampler); z feature in
// the current sensor frame, remission as the scan holds it. Throws pls4d::Error for a missing or bad sequence.
inline model::NetworkInput realVolume(const VolumeArgs& args, std::size_t& current_points) {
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
      in.remission.push_back(cloud.remission(i));
    }
  }
  return in;
}

// The volume's points relative to its first one, as the pyramid is timed on its own.
inline std::vector<Eigen::Vector3f> relativePoints(const model::NetworkInput& in) {
  std::vector<Eigen::Vector3f> pts(in.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    pts[i] = Eigen::Vector3f(in.xyzt[4 * i] - in.xyzt[0], in.xyzt[4 * i + 1] - in.xyzt[1], in.xyzt[4 * i + 2] - in.xyzt[2]);
  }
  return pts;
}

}  // namespace pls4d::bench
