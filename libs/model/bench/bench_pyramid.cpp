// bench_pyramid: the point pyramid of a real-sized 4-scan volume (the current SemanticKITTI scan
// whole plus 10% of each of the 3 previous scans, as bench_network), built with the cell-grid
// neighbour search and with nanoflann's kd-tree, interleaved in one process. Prints the medians
// of the whole build, the rows whose neighbours differ (exit 1 unless 0) and those that differ
// only in order; then the cell grid's searches of that pyramid alone (every level's own
// neighbours, pools and upsamples) with its AVX-512 and its portable inner loop, interleaved,
// whose rows must be equal (exit 1 otherwise); then JSON (also written to --json FILE).
// Torch-free: the pyramid is plain C++.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <malloc.h>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "bench_volume_input.hpp"
#include "cell_grid.hpp"
#include "pls4d/model/architecture.hpp"
#include "pls4d/model/point_pyramid.hpp"

namespace {

using namespace pls4d;
using Clock = std::chrono::steady_clock;

struct Args : bench::VolumeArgs {
  Args() { repeats = 7; }
  std::string model = "cpu_small";
};

// Flags with CLI11, as the project's binaries take them.
std::optional<int> parse(int argc, char** argv, Args& a) {
  CLI::App app{"bench_pyramid: the point pyramid of a real 4-scan volume, cell-grid vs kd-tree neighbours (medians)"};
  bench::addVolumeOptions(app, a, "timed rounds after one warm-up, each builds both");
  app.add_option("--model", a.model, "config/model/NAME.yaml: grid, radius, caps")->capture_default_str();
  return bench::parseFlags(app, argc, argv);
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

double ms(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); }

// Rows (neighbours, pools, upsamples over all levels) where the two pyramids differ: with other
// distances (a wrong neighbour: must be 0), and with the same distances only (points at exactly
// equal distances, which the grid orders and caps by index and the kd-tree by its traversal:
// e.g. a finer point halfway between two coarser ones has two nearest).
struct RowDiff {
  std::size_t sets = 0;
  std::size_t order = 0;
};

RowDiff differingRows(const model::PointPyramid& a, const model::PointPyramid& b) {
  RowDiff d;
  // The sorted squared distances of one row's entries from its query (padding: infinity).
  auto distances = [](const std::vector<int64_t>& row, std::size_t r, std::size_t width, const Eigen::Vector3f& q,
                      const std::vector<Eigen::Vector3f>& support) {
    std::vector<float> out;
    for (std::size_t k = r * width; k < (r + 1) * width; ++k) {
      const auto s = static_cast<std::size_t>(row[k]);
      out.push_back(s < support.size() ? (support[s] - q).squaredNorm() : std::numeric_limits<float>::infinity());
    }
    std::sort(out.begin(), out.end());
    return out;
  };
  auto count = [&](const std::vector<int64_t>& x, const std::vector<int64_t>& y, std::size_t width,
                   const std::vector<Eigen::Vector3f>& queries, const std::vector<Eigen::Vector3f>& support) {
    if (x.size() != y.size() || x.size() != queries.size() * width) {
      d.sets += std::max(x.size(), y.size()) / std::max<std::size_t>(width, 1);
      return;
    }
    for (std::size_t r = 0; r < queries.size(); ++r) {
      const auto from = static_cast<std::ptrdiff_t>(r * width), to = static_cast<std::ptrdiff_t>((r + 1) * width);
      if (std::equal(x.begin() + from, x.begin() + to, y.begin() + from)) continue;
      const bool same = distances(x, r, width, queries[r], support) == distances(y, r, width, queries[r], support);
      ++(same ? d.order : d.sets);
    }
  };
  for (std::size_t l = 0; l < a.levels.size(); ++l) {
    const auto& level = a.levels[l];
    const auto h = static_cast<std::size_t>(level.max_neighbors);
    count(level.neighbors, b.levels[l].neighbors, h, level.points, level.points);
    if (l + 1 < a.levels.size()) {
      const auto& coarser = a.levels[l + 1];
      count(level.pools, b.levels[l].pools, h, coarser.points, level.points);
      count(level.upsamples, b.levels[l].upsamples, 1, level.points, coarser.points);
    }
  }
  return d;
}

// Every search the pyramid's build makes with the cell grid, on its own levels, with one inner
// loop: the rows of all of them, one after the other.
std::vector<int64_t> gridSearches(const model::PointPyramid& p, model::detail::CellGrid::Kernel kernel, int threads) {
  std::vector<int64_t> rows;
  auto append = [&rows](const std::vector<int64_t>& r) { rows.insert(rows.end(), r.begin(), r.end()); };
  std::vector<std::optional<model::detail::CellGrid>> grids;
  for (std::size_t l = 0; l < p.levels.size(); ++l) {
    const auto& level = p.levels[l];
    grids.push_back(model::detail::CellGrid::build(level.points, level.radius, threads, kernel));
    if (!grids.back()) throw std::runtime_error("level " + std::to_string(l) + " spans too many cells for the grid");
    append(grids.back()->selfNeighbors(level.points, level.radius, level.max_neighbors, threads));
    if (l == 0) continue;
    const auto& finer = p.levels[l - 1];
    append(grids[l - 1]->radiusNeighbors(level.points, finer.radius, finer.max_neighbors, threads));
    append(grids[l]->radiusNeighbors(finer.points, level.radius, 1, threads));
  }
  return rows;
}

}  // namespace

int main(int argc, char** argv) {
  // As model::configureRuntime sets it up in the network's processes (torch-free here): freed
  // blocks stay in the heap, so repeated builds do not page-fault on every large array.
  mallopt(M_MMAP_MAX, 0);
  mallopt(M_TRIM_THRESHOLD, -1);
  mallopt(M_TOP_PAD, 256 << 20);
  Args args;
  std::vector<Eigen::Vector3f> pts;
  model::PyramidOptions options;
  if (const auto code = parse(argc, argv, args)) return *code;
  try {
    const auto arch = model::loadShippedArchitecture(args.model);
    options.first_grid = static_cast<float>(arch.first_grid);
    options.conv_radius = static_cast<float>(arch.conv_radius);
    options.max_neighbors = arch.max_neighbors;
    options.threads = args.threads;
    std::size_t current = 0;
    pts = bench::relativePoints(bench::realVolume(args, current));
  } catch (const std::exception& e) {
    std::cerr << "bench_pyramid: " << e.what() << "\n";
    return 2;
  }
  std::vector<double> t_grid, t_tree;
  RowDiff differing;
  std::vector<std::size_t> sizes;
  std::optional<model::PointPyramid> built;
  for (int r = 0; r <= args.repeats; ++r) {
    options.search = model::NeighborSearch::kCellGrid;
    const auto t0 = Clock::now();
    const auto a = model::buildPointPyramid(pts, options);
    const auto t1 = Clock::now();
    options.search = model::NeighborSearch::kKdTree;
    const auto b = model::buildPointPyramid(pts, options);
    const auto t2 = Clock::now();
    if (r == 0) {  // warm-up; also the check
      differing = differingRows(a, b);
      for (const auto& level : a.levels) sizes.push_back(level.size());
      built = a;
      continue;
    }
    t_grid.push_back(ms(t0, t1));
    t_tree.push_back(ms(t1, t2));
  }
  using Kernel = model::detail::CellGrid::Kernel;
  std::vector<double> t_vector, t_portable;
  bool same_rows = true;
  for (int r = 0; r <= args.repeats; ++r) {
    const auto t0 = Clock::now();
    const auto v = gridSearches(*built, Kernel::kFastest, args.threads);
    const auto t1 = Clock::now();
    const auto s = gridSearches(*built, Kernel::kPortable, args.threads);
    const auto t2 = Clock::now();
    same_rows = same_rows && v == s;
    if (r == 0) continue;
    t_vector.push_back(ms(t0, t1));
    t_portable.push_back(ms(t1, t2));
  }
  const double sv = median(t_vector), sp = median(t_portable);
  const double g = median(t_grid), k = median(t_tree);
  std::printf("volume: %zu points, %s, %d threads, medians of %d interleaved rounds\n", pts.size(), args.model.c_str(),
              args.threads, args.repeats);
  std::printf("level sizes:");
  for (auto s : sizes) std::printf(" %zu", s);
  std::printf("\n%-10s %10s\n%-10s %10.1f\n%-10s %10.1f\n%-10s %9.2fx\n", "search", "pyramid_ms", "cell_grid", g, "kd_tree",
              k, "speed-up", k / g);
  std::printf("rows with other neighbours: %zu (must be 0); rows that differ only among equal distances: %zu\n",
              differing.sets, differing.order);
  std::printf("\ncell-grid searches alone (build, own neighbours, pools, upsamples of every level)\n%-10s %10s\n"
              "%-10s %10.1f\n%-10s %10.1f\n%-10s %9.2fx\nrows of the two loops equal: %s (must be yes; AVX-512 used "
              "where the CPU has it)\n",
              "loop", "search_ms", "fastest", sv, "portable", sp, "speed-up", sp / sv, same_rows ? "yes" : "no");
  nlohmann::json j{{"volume_points", pts.size()}, {"model", args.model},        {"threads", args.threads},
                   {"repeats", args.repeats},     {"level_sizes", sizes},       {"cell_grid_ms", g},
                   {"kd_tree_ms", k},             {"speedup", k / g},           {"rows_with_other_neighbours", differing.sets},
                   {"rows_reordered", differing.order}, {"search_fastest_ms", sv},
                   {"search_portable_ms", sp},    {"search_speedup", sp / sv},  {"search_rows_equal", same_rows}};
  if (!args.json.empty()) std::ofstream(args.json) << j.dump(2) << "\n";
  std::cout << j.dump() << "\n";
  return differing.sets == 0 && same_rows ? 0 : 1;
}
