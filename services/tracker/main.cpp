// tracker: NetworkOutput -> LabelledScan through pipeline::TrackStage (4D clustering and
// persistent ids; `tracking.tracker` in the tracking YAML swaps in the Kalman baseline). The
// sampler's feedback comes from the inference worker, so the next volume never waits for this.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <chrono>

#include "pls4d/core/error.hpp"
#include "pls4d/core/paths.hpp"
#include "pls4d/interop/public_output_options.hpp"
#include "pls4d/pipeline/head_of_line_queue.hpp"
#include "pls4d/pipeline/pipeline_options.hpp"
#include "pls4d/pipeline/track_stage.hpp"
#include "pls4d/service/frame_log.hpp"
#include "pls4d/service/frame_order.hpp"
#include "pls4d/service/logging.hpp"
#include "pls4d/service/main_loop.hpp"
#include "pls4d/service/options.hpp"
#include "pls4d/service/sample_guard.hpp"
#include "pls4d/service/service_node.hpp"
#include "pls4d/service/stage_publisher.hpp"
#include "pls4d/service/stage_messages.hpp"
#include "pls4d/service/stage_service_options.hpp"
#include "pls4d/service/stage_timer.hpp"
#include "pls4d/service/status_reporter.hpp"
#include "pls4d/tracking/tracking_options.hpp"

using namespace pls4d;

int main(int argc, char** argv) {
  service::ShutdownWatcher shutdown;  // before any thread
  CLI::App app{"tracker: cluster pls4d/network_output in 4D, give persistent ids, publish pls4d/labelled_scan"};
  service::CommonCli cli;
  service::addCommonOptions(app, cli);
  std::string pipeline_file = configPath("pipeline.yaml"), stage_file = configPath("stage_services.yaml");
  std::string tracking_file;
  app.add_option("--pipeline-config", pipeline_file, "pipeline YAML naming the stage configs")->capture_default_str();
  app.add_option("--stage-config", stage_file, "stage services YAML")->capture_default_str();
  app.add_option("--tracking-config", tracking_file, "override the pipeline's tracking YAML (e.g. tracker: kalman)");
  std::string output_file = configPath("public_output.yaml");
  app.add_option("--public-output-config", output_file,
                 "public output YAML: when enabled, public_output is a second labelled_scan reader to wait for")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  try {
    const auto common = service::resolveCommonOptions(cli);
    service::setupLogging("tracker", common.log_level);
    auto options = pipeline::loadPipelineOptions(pipeline_file);
    if (!tracking_file.empty()) options.tracking = tracking::loadTrackerOptions(tracking_file);
    const auto stage_options = service::loadStageServiceOptions(stage_file);
    const LabelConfig labels = LabelConfig::load(options.label_config);
    pipeline::TrackStage stage(options.clustering, options.tracking, labels);
    const service::SeedCandidates seeds = service::seedCandidatesOf(options.clustering);

    service::ServiceNode node(common);
    auto& inputs = node.reader<transport::NetworkOutput>("network_output");
    auto& scans = node.writer<transport::LabelledScan>("labelled_scan");
    auto& timings = node.writer<transport::StageTiming>("stage_timing");
    service::StageTimer timer("tracker");
    service::StatusReporter status(node, "tracker");  // pls4d status
    service::SampleGuard guard("tracker", &status);
    // Readers: the metrics sink and, when enabled, public_output.
    const int readers = 1 + (interop::loadPublicOutputOptions(output_file).enabled ? 1 : 0);
    service::StagePublisher<transport::LabelledScan> publisher(scans, timings, common.publish_timing, readers,
                                                               stage_options.wait_for_readers_s);
    // The tracks and the next id are saved with each frame, so a restarted tracker continues
    // above every id it issued, with its open tracks.
    service::FrameLog log(service::stateFile(common.state_dir, "tracker", common.sensor_id));
    if (log.restored() && !log.state().empty()) {
      stage.restoreState(log.state());
      spdlog::info("resumed from {} after frame {}", service::stateFile(common.state_dir, "tracker", common.sensor_id),
                   log.last() ? log.last()->frame : 0);
    }
    spdlog::info("ready: sensor {}, tracker {}", common.sensor_id, tracking::toString(options.tracking.tracker));
    status.ready();

    // In sensor-stamp order, and each frame in its turn (service::FrameOrder): a restarted
    // tracker may be sent a frame before older ones.
    service::FrameOrder order(std::chrono::milliseconds(stage_options.frame_gap_timeout_ms), log.newest());
    pipeline::HeadOfLineQueue<transport::NetworkOutput> pending;
    using Clock = std::chrono::steady_clock;

    const int rc = service::runMainLoop(
        shutdown, node.waitset(),
        [&] {
          for (auto& msg : inputs.take(4)) {
            if (service::alreadyDone(log, msg.header, inputs.topicName())) continue;
            pending.insert(std::move(msg), Clock::now(), service::stampedBefore<transport::NetworkOutput>);
          }
          while (!pending.empty()) {
            auto& msg = pending.front();
            const service::LoggedFrame frame = service::frameOf(msg.header);
            if (service::alreadyDone(log, msg.header, inputs.topicName())) {  // queued twice
              pending.pop(Clock::now());
              continue;
            }
            // The volume's window names the missing frames the sampler sent at all.
            const service::FrameTurn turn = order.turn(frame, pending.waited(Clock::now()), &msg.scan_frames);
            if (turn == service::FrameTurn::kWait) {  // an older frame may still come
              order.reportWait(frame);
              break;
            }
            guard.run(inputs.topicName(), msg.header.sequence, msg.header.frame, [&] {
              timer.received();
              transport::LabelledScan out;
              if (turn == service::FrameTurn::kLate) {  // its tracks have moved on: label 0, marked
                spdlog::warn("frame {}: arrived after frame {} was tracked: passed on skipped", msg.header.frame,
                             order.last()->frame);
                out = service::skippedLabelledMessage(msg);
              } else if (msg.skipped) {  // skipped by the sampler: every point label 0; the tracks wait for the next
                out = service::skippedLabelledMessage(msg);
              } else {
                const volume::Volume volume = service::toVolume(msg);
                const double stamp = static_cast<double>(msg.header.sensor_stamp_ns) * 1e-9;
                const pipeline::TrackOutput result = stage.process(volume, service::toNetworkOutput(msg, seeds), stamp);
                out = service::toLabelledMessage(result, std::move(msg.header));
              }
              const auto timing = timer.finish(out.header);
              publisher.publish(out, timing, service::payloadBytes(out));
              log.markDone(service::frameOf(out.header), stage.saveState());
              status.done(out.header);
            });
            order.passed(frame);  // tracked, passed on, or dropped as bad input: not waited for
            pending.pop(Clock::now());
          }
          return true;
        },
        std::chrono::milliseconds(50));
    spdlog::info("processed {} frames; {} bytes published per frame; cpu {:.1f} ms per frame", publisher.frames(),
                 publisher.bytesPerFrame(), publisher.cpuMsPerFrame());
    return rc;
  } catch (const Error& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
}
