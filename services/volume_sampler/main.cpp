// volume_sampler: RawScan + ScanPose -> Volume4D through pipeline::VolumeStage, fed back the
// network's predictions (pls4d/feedback, from the inference worker). Each scan's points
// (pls4d/raw_scan) are moved by its pose (pls4d/scan_pose) here, as the Aligner moves them in
// `pls4d run`. A scan is held until the predictions of the past scans of
// its window are in, at most feedback_timeout_ms (drawing the rest of its volume meanwhile:
// VolumeStage::place); then VolumeStage samples those past scans by stand-in predictions and the
// window keeps its scans (see services/README.md, "The feedback loop").
// Scans are taken in order (service::FrameOrder): one that skips ahead waits for older ones a
// little, one that comes after its window moved on is passed on skipped.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <algorithm>

#include "pls4d/core/error.hpp"
#include "pls4d/core/paths.hpp"
#include "pls4d/pipeline/feedback_wait.hpp"
#include "pls4d/pipeline/head_of_line_queue.hpp"
#include "pls4d/pipeline/pipeline_options.hpp"
#include "pls4d/pipeline/volume_stage.hpp"
#include "pls4d/service/frame_join.hpp"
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

using namespace pls4d;
using Clock = std::chrono::steady_clock;

namespace {

// A scan in the common frame with the header it goes on with (the pose's: its trace has ego_align).
struct PlacedScan {
  transport::Header header;
  alignment::AlignedScan scan;
  std::uint32_t points = 0;  // raw points of the scan
  // Put into the window while it waits for the newest past scan's predictions, the rest of its
  // volume drawn (VolumeStage::place): `scan` is moved out then.
  bool placed = false;
};

// Scans (or poses) held for their other half: the 16 a lossless reader holds (qos.yaml).
constexpr std::size_t kJoinFrames = 16;

}  // namespace

int main(int argc, char** argv) {
  service::ShutdownWatcher shutdown;  // before any thread
  CLI::App app{"volume_sampler: 4D volumes of pls4d/raw_scan moved by pls4d/scan_pose, with the network's "
               "feedback, on pls4d/volume"};
  service::CommonCli cli;
  service::addCommonOptions(app, cli);
  std::string pipeline_file = configPath("pipeline.yaml"), stage_file = configPath("stage_services.yaml");
  int timeout_override = -1;
  app.add_option("--pipeline-config", pipeline_file, "pipeline YAML naming the stage configs")->capture_default_str();
  app.add_option("--stage-config", stage_file, "stage services YAML")->capture_default_str();
  app.add_option("--feedback-timeout-ms", timeout_override, "override volume_sampler.feedback_timeout_ms");
  int backlog_override = -1;
  app.add_option("--max-backlog", backlog_override, "override volume_sampler.max_backlog (0 = never skip a scan)");
  CLI11_PARSE(app, argc, argv);
  try {
    const auto common = service::resolveCommonOptions(cli);
    service::setupLogging("volume_sampler", common.log_level);
    const auto options = pipeline::loadPipelineOptions(pipeline_file);
    auto stage_options = service::loadStageServiceOptions(stage_file);
    if (timeout_override >= 0) stage_options.feedback_timeout_ms = timeout_override;
    if (backlog_override >= 0) stage_options.max_backlog = backlog_override;
    const auto max_backlog = static_cast<std::size_t>(stage_options.max_backlog);
    const auto timeout = std::chrono::milliseconds(stage_options.feedback_timeout_ms);
    pipeline::VolumeStage stage(options.volume);
    const auto tau = static_cast<FrameIndex>(options.volume.tau);

    service::ServiceNode node(common);
    auto& scans = node.reader<transport::RawScan>("raw_scan");
    auto& poses = node.reader<transport::ScanPose>("scan_pose");
    auto& feedback = node.reader<transport::ScanFeedback>("feedback");
    auto& volumes = node.writer<transport::Volume4D>("volume");
    auto& timings = node.writer<transport::StageTiming>("stage_timing");
    service::StageTimer timer("volume_sampler");
    service::StatusReporter status(node, "volume_sampler");  // pls4d status
    service::SampleGuard guard("volume_sampler", &status);
    pipeline::FeedbackWait wait(tau, timeout, std::chrono::milliseconds(stage_options.feedback_stall_timeout_ms));
    service::FrameJoin<transport::RawScan, transport::ScanPose> placing(kJoinFrames);
    pipeline::HeadOfLineQueue<PlacedScan> pending;
    service::StagePublisher<transport::Volume4D> publisher(volumes, timings, common.publish_timing, 1,
                                                           stage_options.wait_for_readers_s);
    std::size_t late = 0, skipped = 0, volume_points = 0;
    // A restarted sampler is sent the last scans and predictions again (transient_local): the
    // scans it had sent volumes for rebuild its window instead of being sent again.
    service::FrameLog log(service::stateFile(common.state_dir, "volume_sampler", common.sensor_id));
    service::FrameOrder order(std::chrono::milliseconds(stage_options.frame_gap_timeout_ms), log.newest());
    spdlog::info("ready: sensor {}, tau {}, feedback timeout {} ms, max backlog {}", common.sensor_id, tau,
                 timeout.count(), max_backlog == 0 ? std::string("none (never skips)") : std::to_string(max_backlog));
    status.ready();

    const int rc = service::runMainLoop(
        shutdown, node.waitset(),
        [&] {
          for (auto& fb : feedback.take(16)) {
            wait.predictionArrived(fb.header.sequence, fb.header.frame, Clock::now());
            // A skipped scan's labels are no predictions: it keeps its stand-ins.
            if (!fb.skipped) stage.setPredictions({fb.header.sequence, fb.header.frame}, service::toPredictions(fb));
          }
          // A scan with its pose is placed in the common frame, then queued in sensor-stamp
          // order: a restarted sampler may be sent a scan before older ones.
          const auto placed = [&](auto&& pair) {
            auto& header = pair.second.header;
            guard.run(poses.topicName(), header.sequence, header.frame, [&] {
              alignment::AlignedScan scan = service::toAlignedScan(pair.first, pair.second);
              if (scan.invalid_points > 0)
                spdlog::warn("frame {}: {} of {} points outside the validity range [{}, {}] m: dropped (label 0)",
                             header.frame, scan.invalid_points, scan.size(), pair.second.min_range,
                             pair.second.max_range);
              const auto points = static_cast<std::uint32_t>(scan.size());
              pending.insert(PlacedScan{std::move(header), std::move(scan), points}, Clock::now(),
                             service::stampedBefore<PlacedScan>);
            });
          };
          for (auto& s : scans.take(8)) {
            const auto key = std::make_pair(s.header.sequence, s.header.frame);
            if (auto pair = placing.addFirst(key, std::move(s))) placed(*pair);
          }
          for (auto& p : poses.take(8)) {
            const auto key = std::make_pair(p.header.sequence, p.header.frame);
            if (auto pair = placing.addSecond(key, std::move(p))) placed(*pair);
          }
          for (const auto& [sequence, frame] : placing.takeDropped())
            spdlog::warn("frame {} of sequence {}: its points and its pose did not both come within {} frames of "
                         "each other (a stalled or lost stage): not sampled",
                         frame, sequence, kJoinFrames);
          while (!pending.empty()) {
            auto& msg = pending.front();  // popped below: its scan is moved into the stage
            const service::LoggedFrame frame = service::frameOf(msg.header);
            if (log.done(frame)) {
              const FrameId id{msg.header.sequence, msg.header.frame};
              stage.remember(std::move(msg.scan));
              wait.volumeSent(id.sequence, id.frame);
              if (stage.hasPredictions(id)) wait.predictionArrived(id.sequence, id.frame);
              spdlog::info("frame {}: sent before the restart, back in the window", id.frame);
              order.passed(frame);
              pending.pop(Clock::now());
              continue;
            }
            const service::FrameTurn turn = order.turn(frame, pending.waited(Clock::now()));
            if (turn == service::FrameTurn::kWait) {  // an older scan may still come
              order.reportWait(frame);
              status.waiting();
              break;
            }
            // Late (its window is already past it), or behind the sensor: more than max_backlog
            // newer scans wait. Either way it is skipped (it joins later windows as a past scan
            // where it still fits) and goes down the chain marked as such.
            const bool is_late = turn == service::FrameTurn::kLate;
            if (is_late || (max_backlog > 0 && pending.size() > max_backlog + 1)) {
              guard.run(scans.topicName(), msg.header.sequence, msg.header.frame, [&] {
                timer.received();
                auto out = service::skippedVolumeMessage(msg.header, msg.points);
                if (!msg.placed) stage.remember(std::move(msg.scan));  // else in the window already
                const auto timing = timer.finish(out.header);
                publisher.publish(out, timing, 0);
                log.markDone(service::frameOf(out.header));
                order.passed(frame);
                ++skipped;
                if (is_late) {
                  spdlog::warn("frame {}: arrived after frame {} was sent: skipped", msg.header.frame,
                               order.last()->frame);
                } else {
                  spdlog::warn("frame {}: skipped, {} newer scan(s) waiting (max_backlog {})", msg.header.frame,
                               pending.size() - 1, max_backlog);
                }
                transport::StageTiming t;
                t.header = out.header;
                t.stage = "volume_sampler.skipped";
                timings.write(t);
                status.done(out.header);
              });
              pending.pop(Clock::now());
              continue;
            }
            try {
              const auto waited = pending.waited(Clock::now());
              if (wait.holds(msg.header.sequence, msg.header.frame, waited, Clock::now())) {
                // Meanwhile all of its volume that the newest past scan's predictions do not
                // change is drawn: the feedback loop is then only what is left.
                if (!msg.placed) {
                  stage.place(std::move(msg.scan));
                  msg.placed = true;
                }
                status.waiting();  // for the predictions of past scans
                break;
              }
              timer.received();
              status.busy();
              if (const std::size_t missing = wait.missing(msg.header.sequence, msg.header.frame); missing > 0) {
                ++late;
                spdlog::warn("frame {}: predictions of {} past scan(s) not in after {} ms: sampled by stand-ins",
                             msg.header.frame, missing, timeout.count());
                transport::StageTiming t;
                t.header = msg.header;
                t.stage = "volume_sampler.feedback_late";
                t.processing_ms = std::chrono::duration<double, std::milli>(waited).count();
                timings.write(t);
              }
              const volume::Volume volume = msg.placed ? stage.buildPlaced() : stage.build(std::move(msg.scan));
              wait.volumeSent(msg.header.sequence, msg.header.frame);
              auto out = service::toVolumeMessage(volume, msg.header);
              const auto timing = timer.finish(out.header);
              publisher.publish(out, timing, service::payloadBytes(out));
              log.markDone(service::frameOf(out.header));
              order.passed(frame);
              status.idle();
              status.done(out.header);
              volume_points += volume.size();
              spdlog::debug("frame {}: volume of {} scans, {} points", msg.header.frame, out.num_scans, volume.size());
            } catch (const Error& e) {  // a bad scan is dropped; the service goes on
              guard.drop(scans.topicName(), msg.header.sequence, msg.header.frame, e);
              order.passed(frame);  // not waited for by the next one
            }
            pending.pop(Clock::now());
          }
          return true;
        },
        std::chrono::milliseconds(std::clamp<long>(stage_options.feedback_timeout_ms / 4, 1, 50)));
    spdlog::info("processed {} frames ({} with late feedback, {} skipped); mean volume {} points, {} bytes published per frame; "
                 "cpu {:.1f} ms per frame",
                 publisher.frames(), late, skipped,
                 publisher.frames() > skipped ? volume_points / (publisher.frames() - skipped) : 0,
                 publisher.bytesPerFrame(), publisher.cpuMsPerFrame());
    return rc;
  } catch (const Error& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
}
