// Benchmark: does a subscriber that never reads rt/pls4d/labelled_points slow the pipeline?
// Replays one sequence through scripts/launch (as fast as the chain goes) alternately without
// and with such a subscriber, `--repeats` times each, and prints the median throughput (the
// sink's report: scans/s from the first to the last labelled scan, so start-up is left out)
// and end-to-end latency of both, their ratio, and whether the predictions were identical;
// --json writes the same.
#include <sys/wait.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "pls4d/transport/environment.hpp"
#include "pls4d/transport/participant.hpp"
#include "pls4d/transport/reader.hpp"
#include "pls4d/transport/topic.hpp"

namespace fs = std::filesystem;
using namespace pls4d;

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

std::string readFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A best-effort reader of the public topic that never takes a sample.
struct StuckSubscriber {
  transport::Participant participant;
  transport::Topic<transport::PointCloud2> topic;
  transport::Reader<transport::PointCloud2> reader;
  static transport::QosProfile qos() {
    transport::QosProfile q;
    q.reliability = transport::Reliability::kBestEffort;
    q.history = transport::History::kKeepLast;
    q.depth = 1;
    return q;
  }
  StuckSubscriber(std::uint32_t domain, const std::string& name)
      : participant(domain), topic(participant, name), reader(topic, qos()) {}
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"bench_public_output: pipeline throughput without and with a subscriber that never reads"};
  std::string dataset, sequence, build = "build", out = "out/bench_public_output", json_path, backend = "oracle";
  int repeats = 3;
  std::uint32_t domain = 77;
  app.add_option("--dataset", dataset, "SemanticKITTI-layout root")->required();
  app.add_option("--sequence", sequence, "sequence to replay")->required();
  app.add_option("--build", build, "build folder")->capture_default_str();
  app.add_option("--backend", backend, "oracle | network")->capture_default_str();
  app.add_option("--repeats", repeats, "runs of each kind (alternating)")->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--domain", domain, "DDS domain")->capture_default_str();
  app.add_option("--out", out, "work folder")->capture_default_str();
  app.add_option("--json", json_path, "write the figures here too");
  CLI11_PARSE(app, argc, argv);

  const std::size_t frames = [&] {
    std::size_t n = 0;
    for (const auto& e : fs::directory_iterator(fs::path(dataset) / "sequences" / sequence / "velodyne"))
      n += e.path().extension() == ".bin";
    return n;
  }();
  fs::remove_all(out);
  fs::create_directories(out);
  transport::prepareTransport();
  std::vector<double> alone, stuck, alone_latency, stuck_latency;
  bool identical = true;
  for (int r = 0; r < 2 * repeats; ++r) {
    const bool with_stuck = r % 2 == 1;
    const fs::path dir = fs::path(out) / ((with_stuck ? "stuck_" : "alone_") + std::to_string(r / 2));
    std::unique_ptr<StuckSubscriber> sub;
    if (with_stuck) sub = std::make_unique<StuckSubscriber>(domain, "rt/pls4d/labelled_points");
    const std::string cmd = std::string(PLS4D_SOURCE_DIR) + "/scripts/launch --dataset " + dataset + " --sequence " +
                            sequence + " --build " + build + " --backend " + backend + " --rate 0 --domain " +
                            std::to_string(domain) + " --out " + dir.string() + " > " + dir.string() + ".log 2>&1";
    const int rc = std::system(cmd.c_str());
    if (!WIFEXITED(rc) || WEXITSTATUS(rc) != 0) {
      std::fprintf(stderr, "bench_public_output: launch failed, see %s.log\n", dir.c_str());
      return 1;
    }
    const auto report = nlohmann::json::parse(readFile(dir / "metrics" / ("sequence_" + sequence + ".json")));
    const double scans_per_s = report["timing"]["throughput_scans_per_s"].get<double>();
    (with_stuck ? stuck : alone).push_back(scans_per_s);
    (with_stuck ? stuck_latency : alone_latency).push_back(report["timing"]["end_to_end_ms_p50"].get<double>());
    std::printf("run %d/%d %-6s %.2f scans/s, end-to-end p50 %.0f ms\n", r + 1, 2 * repeats,
                with_stuck ? "stuck" : "alone", scans_per_s, report["timing"]["end_to_end_ms_p50"].get<double>());
    std::fflush(stdout);
    if (with_stuck) {
      const fs::path a = fs::path(out) / ("alone_" + std::to_string(r / 2)) / "sequences" / sequence / "predictions";
      for (const auto& e : fs::directory_iterator(a))
        identical = identical && readFile(e.path()) == readFile(dir / "sequences" / sequence / "predictions" /
                                                                e.path().filename());
    }
  }
  const double ratio = median(stuck) / median(alone);
  std::printf("\n| subscriber | median scans/s (%zu frames) | median end-to-end p50 (ms) |\n|---|---|---|\n", frames);
  std::printf("| none | %.2f | %.0f |\n| never reads | %.2f | %.0f |\n", median(alone), median(alone_latency),
              median(stuck), median(stuck_latency));
  std::printf("ratio never-reads / none: %.3f; predictions identical: %s\n", ratio, identical ? "yes" : "no");
  if (!json_path.empty()) {
    nlohmann::json j = {{"frames", frames},          {"repeats", repeats},
                        {"alone_scans_per_s", alone}, {"stuck_scans_per_s", stuck},
                        {"median_alone", median(alone)}, {"median_stuck", median(stuck)},
                        {"median_latency_ms_alone", median(alone_latency)},
                        {"median_latency_ms_stuck", median(stuck_latency)},
                        {"ratio", ratio},            {"identical", identical}};
    std::ofstream(json_path) << j.dump(2) << "\n";
  }
  return identical ? 0 : 1;
}
