// bench_cluster_track: inference clustering + cross-volume association on one tau = 4 volume
// (120k current points + 3 x 12k past points, ~17% thing points, 50 moving instances, oracle
// embeddings). Prints medians as a table and as JSON (--json FILE, else a last JSON line).
#include <malloc.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <numeric>
#include <random>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "pls4d/clustering/clusterer.hpp"
#include "pls4d/clustering/oracle_outputs.hpp"
#include "pls4d/tracking/tracker_interface.hpp"

namespace {

using namespace pls4d;

struct Scan {
  std::vector<float> xyz;
  std::vector<std::uint32_t> gt;
};

struct Volume {
  std::vector<FrameIndex> frame;
  std::vector<std::uint32_t> index, gt, instance;
  std::vector<std::uint8_t> semantic;
  std::vector<float> xyz, time;
  clustering::OracleOutputs oracle;
  std::size_t size() const { return gt.size(); }
  tracking::TrackerInput trackerInput(FrameIndex current) const {
    tracking::TrackerInput in;
    in.sequence = "bench";
    in.current_frame = current;
    in.num_points = size();
    in.source_frame = frame.data();
    in.source_index = index.data();
    in.instance = instance.data();
    in.semantic = semantic.data();
    in.xyz = xyz.data();
    return in;
  }
  clustering::OracleOutputs reference_oracle;  // unit variances: what the reference sum expects
  clustering::ClusterInput clusterInput(bool reference = false) const {
    return clustering::oracleInput(reference ? reference_oracle : oracle, xyz.data(), time.data(), semantic.data(), size());
  }
};

Scan makeScan(int frame, int points, double thing_share, int objects, std::mt19937& rng) {
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::mt19937 layout(99);  // the same objects in every frame
  std::uniform_real_distribution<float> pos(-45.0f, 45.0f), vel(-0.8f, 0.8f);
  std::vector<std::array<float, 4>> obj(static_cast<std::size_t>(objects));
  for (auto& o : obj) o = {pos(layout), pos(layout), vel(layout), vel(layout)};
  Scan s;
  const int thing_points = static_cast<int>(points * thing_share);
  for (int i = 0; i < points; ++i) {
    if (i < thing_points) {
      const auto k = static_cast<std::size_t>(i % objects);
      const float cx = obj[k][0] + obj[k][2] * static_cast<float>(frame), cy = obj[k][1] + obj[k][3] * static_cast<float>(frame);
      s.xyz.insert(s.xyz.end(), {cx + 2.2f * u(rng), cy + 0.9f * u(rng), 0.8f + 0.7f * u(rng)});
      s.gt.push_back(static_cast<std::uint32_t>(k + 1));
    } else {
      s.xyz.insert(s.xyz.end(), {50.0f * u(rng), 50.0f * u(rng), 0.1f * u(rng)});
      s.gt.push_back(0);
    }
  }
  return s;
}

// Current scan whole; each past scan: `past_points` random points of it.
Volume makeVolume(const std::vector<Scan>& scans, int current, int tau, int past_points, std::size_t dim, std::mt19937& rng) {
  Volume v;
  for (int f = current - tau + 1; f <= current; ++f) {
    const Scan& s = scans[static_cast<std::size_t>(f)];
    std::vector<std::uint32_t> pick(s.gt.size());
    std::iota(pick.begin(), pick.end(), 0u);
    if (f != current) {
      std::shuffle(pick.begin(), pick.end(), rng);
      pick.resize(static_cast<std::size_t>(past_points));
    }
    for (const auto i : pick) {
      v.frame.push_back(static_cast<FrameIndex>(f));
      v.index.push_back(i);
      v.gt.push_back(s.gt[i]);
      v.semantic.push_back(s.gt[i] ? 1 : 9);
      v.xyz.insert(v.xyz.end(), &s.xyz[3 * i], &s.xyz[3 * i] + 3);
      v.time.push_back(static_cast<float>(current - f));
    }
  }
  clustering::OracleOptions oo;
  oo.embedding_dim = dim;
  v.oracle = clustering::makeOracleOutputs(v.xyz.data(), v.size(), v.gt.data(), oo);
  oo.embedding_variance = oo.xyz_variance = oo.time_variance = 1.0f;
  v.reference_oracle = clustering::makeOracleOutputs(v.xyz.data(), v.size(), v.gt.data(), oo);
  return v;
}

double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// Thread CPU time: on a shared machine wall time also counts waiting for a core.
double cpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}

// FNV-1a over the per-point instance ids and the instance records: equal checksums before and
// after an optimisation mean identical clustering output on this volume.
std::uint64_t checksum(const clustering::ClusterResult& r) {
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&h](std::uint64_t v) {
    for (int b = 0; b < 8; ++b) h = (h ^ ((v >> (8 * b)) & 0xFFu)) * 1099511628211ull;
  };
  for (const auto id : r.instance) mix(id);
  for (const auto& k : r.instances) {
    std::uint32_t obj = 0;
    std::memcpy(&obj, &k.mean_objectness, sizeof obj);
    mix(k.size);
    mix(k.seed);
    mix(static_cast<std::uint64_t>(k.majority_class));
    mix(obj);
  }
  return h;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"bench_cluster_track: median time of inference clustering and cross-volume association per tau = 4 volume"};
  int reps = 21, objects = 50, current_points = 120000, past_points = 12000;
  std::size_t dim = 32;
  double thing_share = 0.17;
  std::string json_path;
  bool no_mallopt = false;
  app.add_flag("--no-mallopt", no_mallopt, "leave glibc's allocator settings alone");
  app.add_option("--reps", reps, "repetitions (median reported)")->check(CLI::PositiveNumber);
  app.add_option("--dim", dim, "learned embedding dims (the reference network has 256)")->check(CLI::Range(3, 1024));
  app.add_option("--objects", objects, "moving instances")->check(CLI::PositiveNumber);
  app.add_option("--current-points", current_points, "points of the current scan")->check(CLI::PositiveNumber);
  app.add_option("--past-points", past_points, "points sampled from each past scan")->check(CLI::PositiveNumber);
  app.add_option("--thing-share", thing_share, "share of thing points")->check(CLI::Range(0.0, 1.0));
  app.add_option("--json", json_path, "write the figures as JSON to this file (else printed as the last line)");
  CLI11_PARSE(app, argc, argv);
  if (!no_mallopt) {
    // As a long-running service would: keep freed memory mapped, so that
    // per-volume buffers do not page-fault afresh on every call.
    mallopt(M_MMAP_MAX, 0);
    mallopt(M_TRIM_THRESHOLD, -1);
    mallopt(M_TOP_PAD, 64 << 20);
  }

  const int tau = 4, current = 4;
  std::mt19937 rng(2024);
  std::vector<Scan> scans;
  for (int f = 0; f <= current; ++f) scans.push_back(makeScan(f, current_points, thing_share, objects, rng));
  Volume prev = makeVolume(scans, current - 1, tau, past_points, dim, rng);
  Volume cur = makeVolume(scans, current, tau, past_points, dim, rng);

  clustering::ClusteringOptions gaussian_options;  // paper defaults (config/clustering.yaml)
  clustering::ClusteringOptions reference_options = gaussian_options;
  reference_options.membership = clustering::Membership::kReferenceSum;
  const clustering::Clusterer gaussian(gaussian_options), reference(reference_options);
  prev.instance = gaussian.cluster(prev.clusterInput()).instance;
  const auto labels = LabelConfig::loadDefault();

  std::vector<double> c_cluster, c_assoc, c_total;
  std::size_t seeds = 0, evaluations = 0;
  std::uint64_t gaussian_checksum = 0, reference_checksum = 0;
  std::vector<double> t_cluster, t_reference, t_assoc, t_kalman, t_total;
  std::size_t instances = 0, reference_instances = 0, tracks = 0, things = 0;
  for (int r = 0; r < reps; ++r) {
    double c0 = cpuMs();
    auto t0 = std::chrono::steady_clock::now();
    const auto result = gaussian.cluster(cur.clusterInput());
    t_cluster.push_back(msSince(t0));
    c_cluster.push_back(cpuMs() - c0);
    seeds = result.seeds_tried;
    evaluations = result.evaluations;
    instances = result.instances.size();
    gaussian_checksum = checksum(result);
    cur.instance = result.instance;

    t0 = std::chrono::steady_clock::now();
    const auto reference_result = reference.cluster(cur.clusterInput(true));
    t_reference.push_back(msSince(t0));
    reference_instances = reference_result.instances.size();
    reference_checksum = checksum(reference_result);

    tracking::TrackerOptions to;
    auto tracker = tracking::CreateTracker(to, labels);
    tracker->track(prev.trackerInput(current - 1));  // state of the previous volume, not timed
    c0 = cpuMs();
    t0 = std::chrono::steady_clock::now();
    const auto tracked = tracker->track(cur.trackerInput(current));
    t_assoc.push_back(msSince(t0));
    c_assoc.push_back(cpuMs() - c0);
    c_total.push_back(c_cluster.back() + c_assoc.back());
    tracks = tracked.assignment.size();
    t_total.push_back(t_cluster.back() + t_assoc.back());

    to.tracker = tracking::TrackerKind::kKalman;
    auto kalman = tracking::CreateTracker(to, labels);
    kalman->track(prev.trackerInput(current - 1));
    t0 = std::chrono::steady_clock::now();
    kalman->track(cur.trackerInput(current));
    t_kalman.push_back(msSince(t0));
  }
  for (const auto g : cur.gt) things += g != 0;

  const double mc = median(t_cluster), mr = median(t_reference), ma = median(t_assoc), mk = median(t_kalman), mt = median(t_total);
  std::printf("bench_cluster_track: volume %zu points (%zu thing), %d objects, embedding %zu+4 dims, %d reps, 1 thread%s\n",
              cur.size(), things, objects, dim, reps, no_mallopt ? "" : ", mallopt");
  const double cc = median(c_cluster), ca = median(c_assoc), ct = median(c_total);
  std::printf("  %-34s %10s %10s\n", "stage", "wall ms", "cpu ms");
  std::printf("  %-34s %10.3f %10.3f   (%zu instances, %zu seeds, %zu evaluations)\n", "clustering (gaussian)", mc, cc, instances, seeds,
              evaluations);
  std::printf("  %-34s %10.3f   (%zu instances, x%.2f of gaussian)\n", "clustering (reference_sum)", mr, reference_instances, mr / mc);
  std::printf("  %-34s %10.3f %10.3f   (%zu tracked)\n", "association (4D volumes)", ma, ca, tracks);
  std::printf("  %-34s %10.3f\n", "kalman baseline (single scan)", mk);
  std::printf("  %-34s %10.3f %10.3f   (target <= 10 ms)\n", "total (clustering + association)", mt, ct);
  std::printf("  output checksums: gaussian %016llx, reference_sum %016llx\n", static_cast<unsigned long long>(gaussian_checksum),
              static_cast<unsigned long long>(reference_checksum));

  nlohmann::json j = {{"bench", "bench_cluster_track"},       {"points", cur.size()},      {"thing_points", things},
                      {"objects", objects},                   {"embedding_dim", dim},      {"reps", reps}, {"mallopt", !no_mallopt},
                      {"instances", instances},               {"tracked", tracks},         {"clustering_ms", mc},
                      {"clustering_reference_ms", mr}, {"reference_instances", reference_instances},        {"reference_over_gaussian", mr / mc},
                      {"association_ms", ma},                 {"kalman_ms", mk},           {"total_ms", mt},
                      {"clustering_cpu_ms", cc},              {"association_cpu_ms", ca},  {"total_cpu_ms", ct},
                      {"seeds_tried", seeds},                 {"evaluations", evaluations},
                      {"gaussian_checksum", gaussian_checksum}, {"reference_checksum", reference_checksum}};
  if (!json_path.empty()) {
    std::ofstream(json_path) << j.dump(2) << "\n";
  } else {
    std::printf("%s\n", j.dump().c_str());
  }
  return 0;
}
