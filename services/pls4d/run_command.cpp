// pls4d run: the whole chain in one process over a SemanticKITTI-layout dataset, writing
// predictions as the official tools read them and the metrics at the end.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>
#include <vector>

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include "commands.hpp"
#include "public_output_sink.hpp"
#include "sequence_list.hpp"
#include "pls4d/alignment/pose_table.hpp"
#include "pls4d/alignment/transform_scan.hpp"
#include "pls4d/core/error.hpp"
#include "pls4d/core/paths.hpp"
#include "pls4d/interop/public_output_options.hpp"
#include "pls4d/kitti/sequence.hpp"
#include "pls4d/metrics/evaluator.hpp"
#include "pls4d/metrics/report.hpp"
#include "pls4d/pipeline/network_backend.hpp"
#include "pls4d/pipeline/pipeline.hpp"

namespace pls4d::cli {
namespace {

struct RunArgs {
  std::string dataset;
  std::string sequences;
  std::string config = configPath("pipeline.yaml");
  std::string out = "out/run";
  std::string backend;
  std::string checkpoint;
  std::string metrics_config = configPath("metrics.yaml");
  int max_frames = 0;
  bool identity_poses = false;
  bool overwrite = false;
  PublicOutputArgs output;
  std::string public_output_config = configPath("public_output.yaml");
};

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

int runPipeline(const RunArgs& args) {
  auto options = pipeline::loadPipelineOptions(args.config);
  if (!args.backend.empty()) options.backend = pipeline::parseBackend(args.backend, "--backend");
  if (!args.checkpoint.empty()) options.checkpoint = args.checkpoint;
  const kitti::Dataset dataset(args.dataset);
  const auto ids = args.sequences.empty() ? dataset.sequenceIds() : parseSequences(args.sequences);
  // Before anything is loaded or written: every sequence opens and every pose is checked (no
  // poses.txt is an error unless asked for; a pose that is not rigid is named with its frame).
  std::vector<kitti::Sequence> sequences;
  for (const auto& id : ids) {
    sequences.push_back(dataset.sequence(id));
    const auto& seq = sequences.back();
    alignment::PoseTable(seq.posesForAlignment(args.identity_poses), (seq.dir() / "poses.txt").string(),
                         options.alignment.rotation_tolerance);
    if (!seq.hasPoses()) spdlog::warn("run: sequence {} has no poses.txt: identity poses (--identity-poses)", id);
  }
  kitti::preparePredictionRoot(args.out, args.overwrite);
  LabelConfig labels = LabelConfig::load(options.label_config);
  auto backend = pipeline::CreateInferenceBackend(options, labels);
  pipeline::Pipeline chain(options, std::move(labels), std::move(backend));
  std::unique_ptr<PublicOutputSink> output;
  if (args.output.enabled())
    output = std::make_unique<PublicOutputSink>(args.output, chain.labels(),
                                                interop::loadPublicOutputOptions(args.public_output_config));
  Pose pose_in_origin = Pose::Identity();

  metrics::Evaluator evaluator(chain.labels(), metrics::loadMetricsOptions(args.metrics_config));
  bool have_ground_truth = true;
  std::vector<double> total_ms, inference_ms;
  std::size_t frames_done = 0, invalid_points = 0, scans_with_invalid = 0;
  const auto t_start = std::chrono::steady_clock::now();
  auto last_log = t_start;

  for (const kitti::Sequence& seq : sequences) {
    const SequenceId& id = seq.id();
    const std::size_t n = args.max_frames > 0 ? std::min<std::size_t>(seq.size(), args.max_frames) : seq.size();
    have_ground_truth = have_ground_truth && seq.hasLabels();
    for (std::size_t i = 0; i < n; ++i) {
      const kitti::Frame frame = seq.frame(i);
      const pipeline::LabelledScan scan = chain.process(frame, output ? &pose_in_origin : nullptr);
      kitti::writePrediction(args.out, id, frame.id.frame, scan.labels);
      if (output) {
        interop::SensorFrameScan sensor{frame.id, {}, pose_in_origin, 0};
        sensor.points = alignment::keepValidityRange(frame.cloud, options.alignment, sensor.invalid_points);
        output->add(sensor, scan.labels, std::llround(frame.stamp * 1e9));
      }
      if (seq.hasLabels()) evaluator.addFrame(id, frame.labels, scan.labels, seq.labelPath(i).string(), "prediction");
      invalid_points += scan.invalid_points;
      scans_with_invalid += scan.invalid_points > 0 ? 1 : 0;
      total_ms.push_back(scan.timings.totalMs());
      inference_ms.push_back(scan.timings.inference_ms);
      ++frames_done;
      const auto now = std::chrono::steady_clock::now();
      if (now - last_log > std::chrono::seconds(5) || (i + 1 == n)) {
        spdlog::info("run: sequence {} frame {}/{}: {} points, volume {} points, {:.0f} ms (network {:.0f} ms)", id,
                     i + 1, n, scan.timings.scan_points, scan.timings.volume_points, scan.timings.totalMs(),
                     scan.timings.inference_ms);
        last_log = now;
      }
    }
  }
  if (output) output->close();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  spdlog::info("run: {} frames in {:.1f} s, median {:.0f} ms per scan (network {:.0f} ms); predictions in {}",
               frames_done, seconds, median(total_ms), median(inference_ms),
               (std::filesystem::path(args.out) / "sequences").string());
  if (invalid_points > 0) {
    spdlog::warn("run: {} points in {} scan(s) outside the validity range (volume.yaml alignment: min_range, "
                 "max_range): dropped, labelled 0", invalid_points, scans_with_invalid);
  }

  if (have_ground_truth && frames_done > 0) {
    const auto summary = evaluator.summary();
    std::fputs(metrics::formatText(summary).c_str(), stdout);
    nlohmann::json j = metrics::toJson(summary);
    j["run"] = {{"frames", frames_done},
                {"seconds", seconds},
                {"median_ms_per_scan", median(total_ms)},
                {"median_network_ms", median(inference_ms)},
                {"backend", pipeline::toString(options.backend)},
                {"invalid_points", {{"points", invalid_points}, {"scans", scans_with_invalid}}},
                {"predictions", (std::filesystem::path(args.out) / "sequences").string()}};
    const auto base = std::filesystem::path(args.out) / "metrics";
    metrics::writeReportFiles(base, j, metrics::formatText(summary));
    std::printf("predictions: %s\nmetrics (JSON): %s.json\n", (std::filesystem::path(args.out) / "sequences").c_str(),
                base.c_str());
  }
  return 0;
}

}  // namespace

Command addRunCommand(CLI::App& parent) {
  auto args = std::make_shared<RunArgs>();
  CLI::App* app = parent.add_subcommand("run", "Run the whole 4D panoptic pipeline in one process over a dataset");
  app->add_option("--dataset", args->dataset, "SemanticKITTI-layout root (ROOT/sequences/NN)")->required();
  app->add_option("--sequences", args->sequences, "comma-separated sequence names (default: all)");
  app->add_option("--config", args->config, "pipeline configuration")->capture_default_str();
  app->add_option("--out", args->out, "output root: OUT/sequences/NN/predictions/NNNNNN.label")->capture_default_str();
  app->add_option("--backend", args->backend, "override the config's backend: network | oracle | oracle:semantic | oracle:objectness | oracle:embedding");
  app->add_option("--checkpoint", args->checkpoint, "override the config's model checkpoint");
  app->add_option("--metrics-config", args->metrics_config, "metrics configuration")->capture_default_str();
  app->add_option("--max-frames", args->max_frames, "at most this many frames per sequence (0 = all)")
      ->check(CLI::NonNegativeNumber);
  app->add_flag("--overwrite", args->overwrite,
                "clear a non-empty --out (a run's outputs only) first; without it such an --out is an error");
  app->add_flag("--identity-poses", args->identity_poses,
                "align a sequence without poses.txt with identity poses (a static sensor); otherwise an error");
  app->add_flag("--publish", args->output.publish,
                "also publish each scan on rt/pls4d/labelled_points (ROS 2 PointCloud2) and rt/pls4d/instances");
  app->add_option("--domain", args->output.domain, "DDS domain of --publish (a ROS 2 node's ROS_DOMAIN_ID)")
      ->capture_default_str();
  app->add_option("--publish-wait-readers", args->output.wait_for_readers,
                  "with --publish: wait up to 10 s for this many subscribers before the first scan")
      ->check(CLI::NonNegativeNumber);
  app->add_option("--record", args->output.record,
                  "write the labelled points and instances to this MCAP file (ROS 2 schemas; Foxglove opens it)");
  app->add_option("--public-output-config", args->public_output_config, "public output YAML (frame_id)")
      ->capture_default_str();
  return {app, [args] { return runPipeline(*args); }};
}

}  // namespace pls4d::cli
