// metrics_sink: scores pls4d/labelled_scan against pls4d/ground_truth with metrics::Evaluator
// (running LSTQ etc. on pls4d/metrics), gathers per-stage latency from the stage traces, writes
// a report (JSON + table) at the end of each sequence and, with --out, the predictions in the
// SemanticKITTI layout (kitti::writePrediction), as `pls4d run` does.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <filesystem>
#include <fstream>
#include <map>

#include "pls4d/core/error.hpp"
#include "pls4d/core/paths.hpp"
#include "pls4d/kitti/sequence.hpp"
#include "pls4d/metrics/evaluator.hpp"
#include "pls4d/metrics/report.hpp"
#include "pls4d/pipeline/pipeline_options.hpp"
#include "pls4d/service/logging.hpp"
#include "pls4d/service/main_loop.hpp"
#include "pls4d/service/options.hpp"
#include "pls4d/service/sample_guard.hpp"
#include "pls4d/service/stage_messages.hpp"
#include "pls4d/service/stage_timer.hpp"
#include "pls4d/transport/environment.hpp"
#include "pls4d/transport/reader.hpp"
#include "pls4d/transport/writer.hpp"
#include "stage_latency.hpp"

using namespace pls4d;

namespace {

// One sequence's accumulators.
struct SequenceState {
  SequenceId id;
  std::unique_ptr<metrics::Evaluator> evaluator;
  metrics_sink::StageLatency latency;
  std::map<FrameIndex, std::vector<std::uint32_t>> gt, pred;  // waiting for their partner
};

transport::MetricsReport toReport(const metrics::EvalSummary& s, const transport::Header& header) {
  transport::MetricsReport r;
  r.header = header;
  r.header.trace.clear();
  r.frames_evaluated = static_cast<std::uint32_t>(s.frames);
  auto add = [&r](const char* name, double v) {
    r.names.emplace_back(name);
    r.values.push_back(v);
  };
  if (s.lstq) {
    add("LSTQ", s.lstq->lstq);
    add("S_assoc", s.lstq->s_assoc);
    add("S_cls", s.lstq->s_cls);
    add("IoU_things", s.lstq->iou_things);
    add("IoU_stuff", s.lstq->iou_stuff);
  }
  if (s.panoptic) {
    add("PQ", s.panoptic->pq);
    add("mIoU", s.panoptic->miou);
  }
  return r;
}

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

    transport::prepareTransport();
    transport::Participant participant(common.domain);
    const auto config = transport::loadDefaultTransportConfig();
    transport::Topic<transport::LabelledScan> scan_topic(participant, config.topic("labelled_scan").name);
    transport::Topic<transport::GroundTruthLabels> gt_topic(participant, config.topic("ground_truth").name);
    transport::Topic<transport::StageTiming> timing_topic(participant, config.topic("stage_timing").name);
    transport::Topic<transport::MetricsReport> report_topic(participant, config.topic("metrics").name);
    transport::Reader<transport::LabelledScan> scans(scan_topic, config.topicProfile("labelled_scan"),
                                                     common.sensor_id);
    transport::Reader<transport::GroundTruthLabels> truth(gt_topic, config.topicProfile("ground_truth"),
                                                          common.sensor_id);
    transport::Reader<transport::StageTiming> stage_timings(timing_topic, config.topicProfile("stage_timing"),
                                                            common.sensor_id);
    transport::Writer<transport::MetricsReport> reports(report_topic, config.topicProfile("metrics"), common.sensor_id);
    transport::WaitSet waitset(participant);
    waitset.attach(scans);
    waitset.attach(truth);
    waitset.attach(stage_timings);

    std::map<SequenceId, SequenceState> sequences;
    std::size_t received = 0;
    transport::Header last_header;
    auto state = [&](const SequenceId& id) -> SequenceState& {
      auto& s = sequences[id];
      if (!s.evaluator) {
        s.id = id;
        s.evaluator = std::make_unique<metrics::Evaluator>(labels, metrics_options);
      }
      return s;
    };
    auto evaluateReady = [&](SequenceState& s) {
      for (auto it = s.pred.begin(); it != s.pred.end();) {
        const auto g = s.gt.find(it->first);
        if (g == s.gt.end()) {
          ++it;
          continue;
        }
        s.evaluator->addFrame(s.id, g->second, it->second, "ground truth frame " + std::to_string(it->first),
                              "prediction frame " + std::to_string(it->first));
        s.gt.erase(g);
        it = s.pred.erase(it);
        reports.write(toReport(s.evaluator->summary(), last_header));
      }
    };
    auto writeReport = [&](SequenceState& s) {
      std::filesystem::create_directories(report_dir);
      const auto summary = s.evaluator->summary();
      nlohmann::json j = {{"sensor", common.sensor_id}, {"sequence", s.id}, {"timing", s.latency.toJson()}};
      if (summary.frames > 0) j["metrics"] = metrics::toJson(summary);
      const std::string text =
          (summary.frames > 0 ? metrics::formatText(summary) : std::string()) + s.latency.formatTable();
      const auto base = std::filesystem::path(report_dir) / ("sequence_" + s.id);
      std::ofstream(base.string() + ".json") << j.dump(2) << "\n";
      std::ofstream(base.string() + ".txt") << text;
      std::fputs(("sequence " + s.id + " (sensor " + common.sensor_id + ")\n" + text).c_str(), stdout);
      std::fflush(stdout);
      spdlog::info("sequence {}: report in {}.json", s.id, base.string());
    };
    SequenceId current;
    service::SampleGuard guard("metrics_sink");
    spdlog::info("ready: sensor {}, predictions {}", common.sensor_id, out_root.empty() ? "not written" : out_root);

    int rc = service::runMainLoop(
        shutdown, waitset,
        [&] {
          for (auto& g : truth.take(16)) {
            auto& s = state(g.header.sequence);
            s.gt[g.header.frame] = std::move(g.labels);
            evaluateReady(s);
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
              s.pred[msg.header.frame] = std::move(raw);
              last_header = msg.header;
              evaluateReady(s);
            });
            ++received;  // a dropped scan still counts as seen, so the sink still ends
          }
          return expect_frames == 0 || received < expect_frames;
        },
        std::chrono::milliseconds(100));
    if (!current.empty()) writeReport(state(current));
    spdlog::info("processed {} frames", received);
    return rc;
  } catch (const Error& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
}
