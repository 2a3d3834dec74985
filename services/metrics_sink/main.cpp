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
#include "pls4d/pipeline/pipeline_options.hpp"
#include "pls4d/service/cpu_meter.hpp"
#include "pls4d/service/frame_log.hpp"
#include "pls4d/service/logging.hpp"
#include "pls4d/service/main_loop.hpp"
#include "pls4d/service/options.hpp"
#include "pls4d/service/sample_guard.hpp"
#include "pls4d/service/service_node.hpp"
#include "pls4d/service/stage_messages.hpp"
#include "pls4d/service/stage_timer.hpp"
#include "pls4d/service/status_reporter.hpp"
#include "pls4d/service/stage_service_options.hpp"
#include "frame_ledger.hpp"
#include "scored_inputs.hpp"
#include "sequence_reports.hpp"

using namespace pls4d;

int main(int argc, char** argv) {
  service::ShutdownWatcher shutdown;  // before any thread
  CLI::App app{"metrics_sink: running metrics, latency report and prediction files of pls4d/labelled_scan"};
  service::CommonCli cli;
  service::addCommonOptions(app, cli);
  std::string pipeline_file = configPath("pipeline.yaml"), metrics_file = configPath("metrics.yaml");
  std::string stage_file = configPath("stage_services.yaml");
  std::string out_root, report_dir = "out/metrics";
  std::size_t expect_frames = 0;
  app.add_option("--pipeline-config", pipeline_file, "pipeline YAML (label configuration)")->capture_default_str();
  app.add_option("--metrics-config", metrics_file, "metrics YAML")->capture_default_str();
  app.add_option("--stage-config", stage_file, "stage services YAML (lost_frame_timeout_ms)")->capture_default_str();
  app.add_option("--out", out_root, "write OUT/sequences/NN/predictions/NNNNNN.label");
  app.add_option("--report-dir", report_dir, "per-sequence reports REPORT_DIR/<seq>.json, .txt")->capture_default_str();
  app.add_option("--frames", expect_frames,
                 "exit once this many labelled scans arrived or were given up as lost (0 = run until a signal)");
  CLI11_PARSE(app, argc, argv);
  try {
    const auto common = service::resolveCommonOptions(cli);
    service::setupLogging("metrics_sink", common.log_level);
    const auto options = pipeline::loadPipelineOptions(pipeline_file);
    const LabelConfig labels = LabelConfig::load(options.label_config);
    const auto metrics_options = metrics::loadMetricsOptions(metrics_file);
    const int lost_after_ms = service::loadStageServiceOptions(stage_file).lost_frame_timeout_ms;
    metrics_sink::FrameLedger ledger{std::chrono::milliseconds(lost_after_ms)};
    service::CpuMeter cpu;

    service::ServiceNode node(common);
    auto& scans = node.reader<transport::LabelledScan>("labelled_scan");
    auto& truth = node.reader<transport::GroundTruthLabels>("ground_truth");
    auto& stage_timings = node.reader<transport::StageTiming>("stage_timing");
    auto& reports = node.writer<transport::MetricsReport>("metrics");

    metrics_sink::SequenceReports sequences(labels, metrics_options, common.sensor_id, report_dir);
    transport::Header last_header;
    auto publishMetrics = [&](const SequenceId& id) {
      reports.write(service::toMetricsMessage(sequences.scorer(id).summary(), last_header));
    };
    auto writeReport = [&](const SequenceId& id, std::size_t tail_lost) {
      const std::string text = sequences.write(id, ledger.notScored(id), tail_lost);
      std::fputs(("sequence " + id + " (sensor " + common.sensor_id + ")\n" + text).c_str(), stdout);
      std::fflush(stdout);
      spdlog::info("sequence {}: report in {}/sequence_{}.json", id, report_dir, id);
    };
    SequenceId current;
    // With a state folder every frame's two halves are kept as they arrive: a restarted sink
    // scores them again and skips what it is sent a second time (transient_local topics).
    const metrics_sink::ScoredInputs kept(common.state_dir.empty()
                                              ? std::filesystem::path()
                                              : std::filesystem::path(common.state_dir) /
                                                    ("metrics_sink-" + common.sensor_id));
    std::size_t restored = 0;
    current = kept.replay(
        [&](const SequenceId& seq, FrameIndex frame, std::vector<std::uint32_t> l) {
          sequences.scorer(seq).addTruth(frame, std::move(l));
        },
        [&](const SequenceId& seq, FrameIndex frame, std::vector<std::uint32_t> l) {
          ledger.received(seq, frame, std::chrono::steady_clock::now());
          sequences.scorer(seq).addPrediction(frame, std::move(l));
          ++restored;
        });
    if (restored > 0) spdlog::info("resumed: {} frame(s) scored before the restart", restored);
    service::StatusReporter status(node, "metrics_sink");  // pls4d status
    service::SampleGuard guard("metrics_sink", &status);
    spdlog::info("ready: sensor {}, predictions {}", common.sensor_id, out_root.empty() ? "not written" : out_root);
    status.ready();

    int rc = service::runMainLoop(
        shutdown, node.waitset(),
        [&] {
          for (auto& g : truth.take(16)) {
            if (kept.hasTruth(g.header.sequence, g.header.frame)) {
              service::logSkipped(truth.topicName(), g.header.sequence, g.header.frame);
              continue;
            }
            const bool scored = guard.run(truth.topicName(), g.header.sequence, g.header.frame, [&] {
              kept.addTruth(g.header.sequence, g.header.frame, g.labels);
              if (sequences.scorer(g.header.sequence).addTruth(g.header.frame, std::move(g.labels)))
                publishMetrics(g.header.sequence);
            });
            if (!scored) ledger.unscored(g.header.sequence, g.header.frame);
          }
          for (auto& t : stage_timings.take(64))
            if (t.stage == "volume_sampler.feedback_late") sequences.countLate(t.header.sequence);
          for (auto& msg : scans.take(8)) {
            const SequenceId sequence = msg.header.sequence;
            const FrameIndex frame = msg.header.frame;
            if (kept.hasPrediction(sequence, frame)) {
              service::logSkipped(scans.topicName(), sequence, frame);
              continue;
            }
            ledger.received(sequence, frame, std::chrono::steady_clock::now());
            const bool scored = guard.run(scans.topicName(), sequence, frame, [&] {
              const auto now = service::nowNs();
              if (!current.empty() && msg.header.sequence != current) writeReport(current, 0);  // sequence ended
              current = msg.header.sequence;
              if (msg.skipped) {
                sequences.countSkipped(current, frame);
                spdlog::warn("sequence {} frame {}: skipped by the sampler (chain behind the sensor), scored as label 0",
                             current, frame);
              } else {
                sequences.addTrace(current, msg.header, now);
                spdlog::debug("sequence {} frame {}: {}", current, frame, metrics_sink::StageLatency::formatTrace(msg.header, now));
              }
              sequences.countInvalid(current, msg.invalid_points);
              auto raw = service::toRawLabels(msg, labels);
              if (!out_root.empty()) kitti::writePrediction(out_root, current, msg.header.frame, raw);
              last_header = msg.header;
              kept.addPrediction(current, msg.header.frame, raw);
              if (sequences.scorer(current).addPrediction(msg.header.frame, std::move(raw))) publishMetrics(current);
              status.done(msg.header);
              cpu.frame();
            });
            if (!scored) ledger.unscored(sequence, frame);
          }
          const auto now = std::chrono::steady_clock::now();
          for (const auto& f : ledger.declareLost(now))
            spdlog::error("sequence {} frame {} lost: not received {} ms after a later frame", f.sequence, f.frame,
                          lost_after_ms);
          if (expect_frames > 0 && ledger.giveUpTail(expect_frames, now))
            spdlog::error("frames lost: nothing arrived for the last of the {} frames expected", expect_frames);
          return expect_frames == 0 || ledger.receivedCount() + ledger.lostCount() < expect_frames;
        },
        std::chrono::milliseconds(100));
    if (!current.empty()) {
      try {
        writeReport(current, ledger.tailLost());
      } catch (const Error& e) {  // the report is lost, but say so and fail
        spdlog::error("{}", e.what());
        rc = 2;
      }
    }
    spdlog::info("processed {} frames; cpu {:.1f} ms per frame", ledger.receivedCount(), cpu.msPerFrame());
    if (ledger.lostCount() + ledger.unscoredCount() > 0) {
      spdlog::error("incomplete: {} frame(s) lost, {} not scored (numbered in the report of their sequence)",
                    ledger.lostCount(), ledger.unscoredCount());
      if (rc == 0) rc = 3;
    }
    return rc;
  } catch (const Error& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
}
