// metrics_sink: scores pls4d/labelled_scan against pls4d/ground_truth with metrics::Evaluator
// (running LSTQ etc. on pls4d/metrics), gathers per-stage latency from the stage traces, writes
// a report (JSON + table) at the end of each sequence and, with --out, the predictions in the
// SemanticKITTI layout (kitti::writePrediction), as `pls4d run` does.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <filesystem>
#include <map>

#include "pls4d/core/error.hpp"
#include "pls4d/core/paths.hpp"
#include "pls4d/kitti/sequence.hpp"
#include "pls4d/metrics/sequence_scorer.hpp"
#include "pls4d/metrics/report.hpp"
#include "pls4d/pipeline/pipeline_options.hpp"
#include "pls4d/service/logging.hpp"
#include "pls4d/service/main_loop.hpp"
#include "pls4d/service/options.hpp"
#include "pls4d/service/sample_guard.hpp"
#include "pls4d/service/service_node.hpp"
#include "pls4d/service/stage_messages.hpp"
#include "pls4d/service/stage_timer.hpp"
#include "stage_latency.hpp"

using namespace pls4d;

namespace {

// One sequence's accumulators.
struct SequenceState {
  std::unique_ptr<metrics::SequenceScorer> scorer;
  metrics_sink::StageLatency latency;
};

}  // namespace

int main(int argc, char** argv) {
  service::ShutdownWatcher shutdown;  // before any thread
  CLI::App app{"metrics_sink: running metrics, latency report and prediction files of pls4d/labelled_scan"};
  service::CommonCli cli;
  service::addCommonOptions(app, cli);
  std::string pipeline_file = configPath("pipeline.yaml"), metrics_file = configPath("metrics.yaml");
  std::string out_root, report_dir = "out/metrics";
  std::size_t expect_frames = 0;
  app.add_option("--pipeline-config", pipeline_file, "pipeline YAML (label configuration)")->capture_default_str();
  app.add_option("--metrics-config", metrics_file, "metrics YAML")->capture_default_str();
  app.add_option("--out", out_root, "write OUT/sequences/NN/predictions/NNNNNN.label");
  app.add_option("--report-dir", report_dir, "per-sequence reports REPORT_DIR/<seq>.json, .txt")->capture_default_str();
  app.add_option("--frames", expect_frames, "exit after this many labelled scans (0 = run until a signal)");
  CLI11_PARSE(app, argc, argv);
  try {
    const auto common = service::resolveCommonOptions(cli);
    service::setupLogging("metrics_sink", common.log_level);
    const auto options = pipeline::loadPipelineOptions(pipeline_file);
    const LabelConfig labels = LabelConfig::load(options.label_config);
    const auto metrics_options = metrics::loadMetricsOptions(metrics_file);

    service::ServiceNode node(common);
    auto& scans = node.reader<transport::LabelledScan>("labelled_scan");
    auto& truth = node.reader<transport::GroundTruthLabels>("ground_truth");
    auto& stage_timings = node.reader<transport::StageTiming>("stage_timing");
    auto& reports = node.writer<transport::MetricsReport>("metrics");

    std::map<SequenceId, SequenceState> sequences;
    std::size_t received = 0;
    transport::Header last_header;
    auto state = [&](const SequenceId& id) -> SequenceState& {
      auto& s = sequences[id];
      if (!s.scorer) s.scorer = std::make_unique<metrics::SequenceScorer>(labels, metrics_options, id);
      return s;
    };
    auto publishMetrics = [&](const SequenceState& s) {
      reports.write(service::toMetricsMessage(s.scorer->summary(), last_header));
    };
    auto writeReport = [&](SequenceState& s) {
      const auto summary = s.scorer->summary();
      nlohmann::json j = {{"sensor", common.sensor_id}, {"sequence", s.scorer->id()}, {"timing", s.latency.toJson()}};
      if (summary.frames > 0) j["metrics"] = metrics::toJson(summary);
      const std::string text =
          (summary.frames > 0 ? metrics::formatText(summary) : std::string()) + s.latency.formatTable();
      const auto base = std::filesystem::path(report_dir) / ("sequence_" + s.scorer->id());
      metrics::writeReportFiles(base, j, text);
      std::fputs(("sequence " + s.scorer->id() + " (sensor " + common.sensor_id + ")\n" + text).c_str(), stdout);
      std::fflush(stdout);
      spdlog::info("sequence {}: report in {}.json", s.scorer->id(), base.string());
    };
    SequenceId current;
    service::SampleGuard guard("metrics_sink");
    spdlog::info("ready: sensor {}, predictions {}", common.sensor_id, out_root.empty() ? "not written" : out_root);

    int rc = service::runMainLoop(
        shutdown, node.waitset(),
        [&] {
          for (auto& g : truth.take(16)) {
            guard.run(truth.topicName(), g.header.sequence, g.header.frame, [&] {
              auto& s = state(g.header.sequence);
              if (s.scorer->addTruth(g.header.frame, std::move(g.labels))) publishMetrics(s);
            });
          }
          for (auto& t : stage_timings.take(64))
            if (t.stage == "volume_sampler.feedback_late") state(t.header.sequence).latency.countLate();
          for (auto& msg : scans.take(8)) {
            guard.run(scans.topicName(), msg.header.sequence, msg.header.frame, [&] {
              const auto now = service::nowNs();
              if (!current.empty() && msg.header.sequence != current) writeReport(state(current));  // sequence ended
              current = msg.header.sequence;
              auto& s = state(current);
              s.latency.add(msg.header, now);
              auto raw = service::toRawLabels(msg, labels);
              if (!out_root.empty()) kitti::writePrediction(out_root, current, msg.header.frame, raw);
              last_header = msg.header;
              if (s.scorer->addPrediction(msg.header.frame, std::move(raw))) publishMetrics(s);
            });
            ++received;  // a dropped scan still counts as seen, so the sink still ends
          }
          return expect_frames == 0 || received < expect_frames;
        },
        std::chrono::milliseconds(100));
    if (!current.empty()) {
      try {
        writeReport(state(current));
      } catch (const Error& e) {  // the report is lost, but say so and fail
        spdlog::error("{}", e.what());
        rc = 2;
      }
    }
    spdlog::info("processed {} frames", received);
    return rc;
  } catch (const Error& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
}
