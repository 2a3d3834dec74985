// bench_kitti_read: how fast the SemanticKITTI readers are, against a plain fread of the same
// bytes (the ceiling) and a naive iostream reader (what the one-fread design avoids).
// Page cache warm: this measures parsing and copying, not the disk.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <functional>
#include <iostream>
#include <random>
#include <sstream>

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "pls4d/kitti/sequence.hpp"

namespace fs = std::filesystem;
using namespace pls4d;
using namespace pls4d::kitti;

namespace {

double medianOf(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

// Median over `repeats` of the time of one call of f for each of `items`, in ms per item.
double medianMs(int repeats, std::size_t items, const std::function<void(std::size_t)>& f) {
  std::vector<double> per_item;
  for (int r = 0; r < repeats; ++r) {
    for (std::size_t i = 0; i < items; ++i) {
      const auto t0 = std::chrono::steady_clock::now();
      f(i);
      per_item.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    }
  }
  return medianOf(per_item);
}

std::vector<float> naiveRead(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::vector<float> values;
  float point[4];
  while (in.read(reinterpret_cast<char*>(point), sizeof(point))) values.insert(values.end(), point, point + 4);
  return values;
}

std::vector<double> naiveParse(const fs::path& file) {
  std::ifstream in(file);
  std::vector<double> values;
  double v;
  while (in >> v) values.push_back(v);
  return values;
}

// A sequence of `frames` scans of ~122k points when the real data is absent.
fs::path writeSyntheticSequence(const fs::path& dir, std::size_t frames) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> c(-80.0f, 80.0f);
  for (std::size_t f = 0; f < frames; ++f) {
    PointCloud cloud;
    for (int i = 0; i < 122000; ++i) cloud.push_back(c(rng), c(rng), c(rng) / 20.0f, 0.3f);
    writeScan(dir / "velodyne" / (frameName(static_cast<std::uint32_t>(f)) + ".bin"), cloud);
    writeLabels(dir / "labels" / (frameName(static_cast<std::uint32_t>(f)) + ".label"),
                std::vector<std::uint32_t>(cloud.size(), 40));
  }
  return dir;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"bench_kitti_read: read speed of velodyne/*.bin, labels/*.label and poses.txt"};
  std::string root = PLS4D_MINI_DATASET_DIR;
  std::string json_file;
  int repeats = 5;
  std::size_t pose_lines = 4541;  // the length of sequence 00's poses.txt
  app.add_option("--root", root, "SemanticKITTI root (a synthetic sequence is used when absent)");
  app.add_option("--repeats", repeats, "passes over the frames")->check(CLI::PositiveNumber);
  app.add_option("--pose-lines", pose_lines, "lines of the poses.txt written for the text benchmark");
  app.add_option("--json", json_file, "also write the figures as JSON to this file");
  CLI11_PARSE(app, argc, argv);

  const fs::path tmp = fs::temp_directory_path() / ("bench_kitti_read-" + std::to_string(::getpid()));
  fs::create_directories(tmp);
  std::vector<fs::path> scans, labels;
  std::string source;
  if (fs::is_directory(fs::path(root) / "sequences")) {
    const Dataset data(root);
    for (const auto& id : data.sequenceIds()) {
      const auto seq = data.sequence(id);
      for (std::size_t i = 0; i < seq.size(); ++i) {
        scans.push_back(seq.scanPath(i));
        if (seq.hasLabels()) labels.push_back(seq.labelPath(i));
      }
    }
    source = root;
  } else {
    const auto seq = Sequence::open(writeSyntheticSequence(tmp / "00", 10));
    for (std::size_t i = 0; i < seq.size(); ++i) {
      scans.push_back(seq.scanPath(i));
      labels.push_back(seq.labelPath(i));
    }
    source = "synthetic (122k points per frame)";
  }
  std::size_t scan_bytes = 0, points = 0;
  for (const auto& s : scans) scan_bytes += fs::file_size(s);
  points = scan_bytes / 16;
  const double mean_scan_mb = static_cast<double>(scan_bytes) / static_cast<double>(scans.size()) / 1e6;

  std::vector<float> buffer;
  const double fread_ms = medianMs(repeats, scans.size(), [&](std::size_t i) {
    std::FILE* f = std::fopen(scans[i].c_str(), "rb");
    buffer.resize(fs::file_size(scans[i]) / 4);
    if (std::fread(buffer.data(), 4, buffer.size(), f) != buffer.size()) std::abort();
    std::fclose(f);
  });
  std::size_t sink = 0;
  const double scan_ms = medianMs(repeats, scans.size(), [&](std::size_t i) { sink += readScan(scans[i]).size(); });
  const double naive_ms = medianMs(repeats, scans.size(), [&](std::size_t i) { sink += naiveRead(scans[i]).size(); });
  const double label_ms = labels.empty() ? 0.0 : medianMs(repeats, labels.size(), [&](std::size_t i) {
    sink += readLabels(labels[i]).size();
  });

  // poses.txt in SemanticKITTI's own %e style, sequence 00's length.
  std::vector<Pose> poses(pose_lines, Pose::Identity());
  {
    std::mt19937 rng(2);
    std::uniform_real_distribution<double> u(-300.0, 300.0);
    std::ofstream out(tmp / "poses.txt");
    char line[512];
    for (std::size_t k = 0; k < pose_lines; ++k) {
      std::snprintf(line, sizeof(line), "%e %e %e %e %e %e %e %e %e %e %e %e\n", 0.99, u(rng) / 1e4, u(rng) / 1e4,
                    u(rng), u(rng) / 1e4, 0.99, u(rng) / 1e4, u(rng) / 30, u(rng) / 1e4, u(rng) / 1e4, 0.99, u(rng));
      out << line;
    }
  }
  const double poses_ms = medianMs(repeats, 1, [&](std::size_t) { sink += readPoses(tmp / "poses.txt").size(); });
  const double naive_poses_ms =
      medianMs(repeats, 1, [&](std::size_t) { sink += naiveParse(tmp / "poses.txt").size(); });
  const double poses_mb = static_cast<double>(fs::file_size(tmp / "poses.txt")) / 1e6;
  fs::remove_all(tmp);

  const double mean_points = static_cast<double>(points) / static_cast<double>(scans.size());
  std::printf("bench_kitti_read: %zu frames from %s, %d passes, medians (page cache warm)\n", scans.size(),
              source.c_str(), repeats);
  std::printf("  mean scan: %.0f points, %.2f MB\n", mean_points, mean_scan_mb);
  std::printf("  %-34s %10s %10s\n", "reader", "ms/frame", "MB/s");
  std::printf("  %-34s %10.3f %10.0f\n", "fread of the .bin (ceiling)", fread_ms, mean_scan_mb / fread_ms * 1e3);
  std::printf("  %-34s %10.3f %10.0f\n", "readScan (checks, NaN scan)", scan_ms, mean_scan_mb / scan_ms * 1e3);
  std::printf("  %-34s %10.3f %10.0f\n", "naive ifstream per point", naive_ms, mean_scan_mb / naive_ms * 1e3);
  std::printf("  %-34s %10.3f %10.0f\n", "readLabels", label_ms, mean_scan_mb / 4 / label_ms * 1e3);
  std::printf("  %-34s %10.3f %10.1f   (%zu lines)\n", "readPoses", poses_ms, poses_mb / poses_ms * 1e3, pose_lines);
  std::printf("  %-34s %10.3f %10.1f\n", "naive ifstream >> double", naive_poses_ms, poses_mb / naive_poses_ms * 1e3);
  std::printf("  ratios: readScan / fread %.2f, naive / readScan %.1f, naive poses / readPoses %.1f\n",
              scan_ms / fread_ms, naive_ms / scan_ms, naive_poses_ms / poses_ms);

  const nlohmann::json j = {
      {"bench", "bench_kitti_read"},
      {"source", source},
      {"frames", scans.size()},
      {"repeats", repeats},
      {"mean_points", mean_points},
      {"fread_ms_per_frame", fread_ms},
      {"read_scan_ms_per_frame", scan_ms},
      {"read_scan_mb_per_s", mean_scan_mb / scan_ms * 1e3},
      {"naive_scan_ms_per_frame", naive_ms},
      {"read_labels_ms_per_frame", label_ms},
      {"read_poses_ms", poses_ms},
      {"read_poses_lines", pose_lines},
      {"naive_poses_ms", naive_poses_ms},
      {"ratio_read_scan_over_fread", scan_ms / fread_ms},
      {"ratio_naive_over_read_scan", naive_ms / scan_ms},
      {"ratio_naive_poses_over_read_poses", naive_poses_ms / poses_ms},
      {"sink", sink}};
  std::cout << j.dump() << "\n";
  if (!json_file.empty()) std::ofstream(json_file) << j.dump(2) << "\n";
  return 0;
}
