// bench_metrics: time the streaming Evaluator on synthetic SemanticKITTI-like label arrays
// (50 frames x 120k points, ~30 tracked instances). The Python reference evaluator needs
// about 2.4-2.8 s for the LSTQ of such a set on these machines (scripts/bench_eval).
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "pls4d/core/ids.hpp"
#include "pls4d/core/label_config.hpp"
#include "pls4d/metrics/evaluator.hpp"
#include "pls4d/metrics/report.hpp"

namespace {

using pls4d::encodeLabel;
using Labels = std::vector<std::uint32_t>;

struct Frames {
  std::vector<Labels> gt, pred;
};

// Scan order is ring by ring, so an object's points come in a few runs, as in real scans.
Frames makeFrames(int frames, int points, int objects, std::uint64_t seed, bool shuffle) {
  std::mt19937_64 rng(seed);
  auto uni = [&](double lo, double hi) { return lo + (hi - lo) * static_cast<double>(rng() >> 11) * 0x1.0p-53; };
  const std::uint32_t stuff[] = {40, 44, 48, 50, 51, 70, 71, 72, 80, 81};
  const std::uint32_t thing[] = {10, 10, 10, 11, 15, 18, 20, 30, 31, 10};
  struct Obj {
    std::uint32_t cls, id;
    int size, start, end;  // frames it is visible in
  };
  std::vector<Obj> objs;
  for (int o = 0; o < objects; ++o) {
    const int start = static_cast<int>(uni(0, frames * 0.6));
    objs.push_back({thing[o % 10], static_cast<std::uint32_t>(o + 1), static_cast<int>(uni(80, 3000)), start,
                    std::min(frames, start + static_cast<int>(uni(10, frames)))});
  }
  const int rings = 64;
  Frames f;
  for (int t = 0; t < frames; ++t) {
    Labels gt(static_cast<std::size_t>(points)), pred(gt.size());
    std::size_t i = 0;
    const int per_ring = points / rings;
    for (int r = 0; r < rings; ++r) {
      std::vector<std::pair<std::uint32_t, int>> runs;  // label, length
      int used = 0;
      for (const auto& o : objs) {
        if (t < o.start || t >= o.end || r % 4 != static_cast<int>(o.id % 4)) continue;
        const int len = o.size / (rings / 4);
        runs.emplace_back(encodeLabel(o.cls, o.id), len);
        used += len;
      }
      int left = per_ring - used;
      while (left > 0) {
        const int len = std::min(left, static_cast<int>(uni(50, 400)));
        runs.emplace_back(stuff[rng() % 10], len);
        left -= len;
      }
      std::shuffle(runs.begin(), runs.end(), rng);
      for (const auto& [label, len] : runs)
        for (int k = 0; k < len && i < gt.size(); ++k) gt[i++] = label;
    }
    for (; i < gt.size(); ++i) gt[i] = (rng() % 20 == 0) ? 0u : 40u;  // a few unlabelled points
    for (std::size_t k = 0; k < gt.size(); ++k) {
      std::uint32_t sem = pls4d::semanticOf(gt[k]), inst = pls4d::instanceOf(gt[k]);
      const double u = uni(0, 1);
      if (u < 0.05) sem = stuff[rng() % 10], inst = 0;  // semantic noise
      if (inst != 0) {
        inst += 100;                                      // prediction ids are offset (>= 20)
        if (inst % 7 == 0 && t > frames / 2) inst += 50;  // an id switch in mid-sequence
        if (inst % 11 == 0) inst -= 1;                    // two objects merged
      }
      pred[k] = encodeLabel(sem, inst);
    }
    if (shuffle) {
      std::vector<std::size_t> perm(gt.size());
      for (std::size_t k = 0; k < perm.size(); ++k) perm[k] = k;
      std::shuffle(perm.begin(), perm.end(), rng);
      Labels g2(gt.size()), p2(gt.size());
      for (std::size_t k = 0; k < perm.size(); ++k) g2[k] = gt[perm[k]], p2[k] = pred[perm[k]];
      gt.swap(g2);
      pred.swap(p2);
    }
    f.gt.push_back(std::move(gt));
    f.pred.push_back(std::move(pred));
  }
  return f;
}

double runOnce(const pls4d::LabelConfig& labels, const Frames& f, pls4d::metrics::MetricSet which,
               pls4d::metrics::EvalSummary* out) {
  const auto t0 = std::chrono::steady_clock::now();
  pls4d::metrics::Evaluator ev(labels, {}, which);
  for (std::size_t i = 0; i < f.gt.size(); ++i) ev.addFrame("08", f.gt[i], f.pred[i]);
  auto s = ev.summary();
  const auto t1 = std::chrono::steady_clock::now();
  if (out) *out = std::move(s);
  return std::chrono::duration<double, std::milli>(t1 - t0).count();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

void writeDataset(const std::filesystem::path& root, const Frames& f) {
  const auto dir = root / "sequences" / "08";
  std::filesystem::create_directories(dir / "labels");
  std::filesystem::create_directories(dir / "predictions");
  for (std::size_t i = 0; i < f.gt.size(); ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "%06zu.label", i);
    std::ofstream(dir / "labels" / name, std::ios::binary)
        .write(reinterpret_cast<const char*>(f.gt[i].data()), static_cast<std::streamsize>(f.gt[i].size() * 4));
    std::ofstream(dir / "predictions" / name, std::ios::binary)
        .write(reinterpret_cast<const char*>(f.pred[i].data()), static_cast<std::streamsize>(f.pred[i].size() * 4));
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"bench_metrics: speed of the streaming evaluator (LSTQ, PQ, MOTSA/PTQ) on synthetic labels"};
  int frames = 50, points = 120000, objects = 30, repeats = 7;
  std::uint64_t seed = 1;
  std::string json_path, write_dir;
  app.add_option("--frames", frames, "frames per run")->check(CLI::PositiveNumber);
  app.add_option("--points", points, "points per frame")->check(CLI::PositiveNumber);
  app.add_option("--objects", objects, "tracked instances")->check(CLI::NonNegativeNumber);
  app.add_option("--repeats", repeats, "timed repetitions (median reported)")->check(CLI::PositiveNumber);
  app.add_option("--seed", seed, "random seed");
  app.add_option("--json", json_path, "also write the figures as JSON to this file");
  app.add_option("--write-dataset", write_dir, "write the synthetic frames as ROOT/sequences/08/{labels,predictions}");
  CLI11_PARSE(app, argc, argv);

  const auto labels = pls4d::LabelConfig::loadDefault();
  const Frames ordered = makeFrames(frames, points, objects, seed, false);
  const Frames shuffled = makeFrames(frames, points, objects, seed, true);
  if (!write_dir.empty()) writeDataset(write_dir, ordered);

  struct Case {
    const char* name;
    const Frames* f;
    pls4d::metrics::MetricSet m;
    double ms = 0;
  };
  std::vector<Case> cases = {{"lstq, scan order", &ordered, {true, false, false}},
                             {"all metrics, scan order", &ordered, {}},
                             {"lstq, shuffled points", &shuffled, {true, false, false}},
                             {"all metrics, shuffled points", &shuffled, {}}};
  pls4d::metrics::EvalSummary summary;
  for (auto& c : cases) {
    std::vector<double> t;
    for (int r = 0; r < repeats; ++r) t.push_back(runOnce(labels, *c.f, c.m, &summary));
    c.ms = median(t);
  }
  runOnce(labels, ordered, {}, &summary);
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  const double peak_mib = static_cast<double>(ru.ru_maxrss) / 1024.0;
  const double input_mib = 2.0 * 2.0 * frames * points * 4.0 / (1 << 20);  // two sets, gt + pred
  const double reference_ms = 2400.0;

  std::printf("bench_metrics: %d frames x %d points, %d instances, one thread, median of %d\n", frames, points,
              objects, repeats);
  std::printf("%-30s %10s %10s %12s %14s\n", "case", "ms/run", "frames/s", "Mpoints/s", "vs ref 2.4 s");
  nlohmann::json j;
  j["frames"] = frames;
  j["points"] = points;
  j["objects"] = objects;
  for (const auto& c : cases) {
    const double fps = frames / (c.ms / 1000.0);
    std::printf("%-30s %10.2f %10.0f %12.1f %13.1fx\n", c.name, c.ms, fps, frames * double(points) / c.ms / 1000.0,
                reference_ms / c.ms);
    j["cases"].push_back({{"case", c.name}, {"median_ms", c.ms}, {"frames_per_s", fps}, {"speedup_vs_2_4s", reference_ms / c.ms}});
  }
  std::printf("peak memory (getrusage): %.1f MiB, of which input label arrays %.1f MiB\n", peak_mib, input_mib);
  std::printf("scores of the last run: LSTQ %.4f  S_assoc %.4f  S_cls %.4f  PQ %.4f  MOTSA %.4f\n", summary.lstq->lstq,
              summary.lstq->s_assoc, summary.lstq->s_cls, summary.panoptic->pq, summary.mots->motsa);
  j["peak_rss_mib"] = peak_mib;
  j["input_mib"] = input_mib;
  j["summary"] = pls4d::metrics::toJson(summary);
  if (!json_path.empty()) std::ofstream(json_path) << j.dump(2) << "\n";
  nlohmann::json last = j;
  last.erase("summary");
  std::cout << last.dump() << std::endl;
  return 0;
}
