// volume_sampler: AlignedScan -> Volume4D through pipeline::VolumeStage, fed back the tracker's
// predictions (pls4d/labelled_scan). A scan is held until the predictions of the past scans of
// its window are in, at most feedback_timeout_ms; then VolumeStage cuts the window (see
// services/README.md, "The feedback loop").
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <deque>
#include <set>

#include "pls4d/core/error.hpp"
#include "pls4d/core/paths.hpp"
#include "pls4d/pipeline/pipeline_options.hpp"
#include "pls4d/pipeline/volume_stage.hpp"
#include "pls4d/service/logging.hpp"
#include "pls4d/service/main_loop.hpp"
#include "pls4d/service/options.hpp"
#include "pls4d/service/sample_guard.hpp"
#include "pls4d/service/stage_publisher.hpp"
#include "pls4d/service/stage_messages.hpp"
#include "pls4d/service/stage_service_options.hpp"
#include "pls4d/service/stage_timer.hpp"
#include "pls4d/transport/environment.hpp"
#include "pls4d/transport/reader.hpp"
#include "pls4d/transport/writer.hpp"

using namespace pls4d;
using Clock = std::chrono::steady_clock;

int main(int argc, char** argv) {
  service::ShutdownWatcher shutdown;  // before any thread
  CLI::App app{"volume_sampler: 4D volumes of pls4d/aligned_scan with the tracker's feedback, on pls4d/volume"};
  service::CommonCli cli;
  service::addCommonOptions(app, cli);
  std::string pipeline_file = configPath("pipeline.yaml"), stage_file = configPath("stage_services.yaml");
  int timeout_override = -1;
  app.add_option("--pipeline-config", pipeline_file, "pipeline YAML naming the stage configs")->capture_default_str();
  app.add_option("--stage-config", stage_file, "stage services YAML")->capture_default_str();
  app.add_option("--feedback-timeout-ms", timeout_override, "override volume_sampler.feedback_timeout_ms");
  CLI11_PARSE(app, argc, argv);
  try {
    const auto common = service::resolveCommonOptions(cli);
    service::setupLogging("volume_sampler", common.log_level);
    const auto options = pipeline::loadPipelineOptions(pipeline_file);
    auto stage_options = service::loadStageServiceOptions(stage_file);
    if (timeout_override >= 0) stage_options.feedback_timeout_ms = timeout_override;
    const auto timeout = std::chrono::milliseconds(stage_options.feedback_timeout_ms);
    pipeline::VolumeStage stage(options.volume);
    const auto tau = static_cast<FrameIndex>(options.volume.tau);

    transport::prepareTransport();
    transport::Participant participant(common.domain);
    const auto config = transport::loadDefaultTransportConfig();
    transport::Topic<transport::AlignedScan> in_topic(participant, config.topic("aligned_scan").name);
    transport::Topic<transport::LabelledScan> fb_topic(participant, config.topic("labelled_scan").name);
    transport::Topic<transport::Volume4D> out_topic(participant, config.topic("volume").name);
    transport::Topic<transport::StageTiming> timing_topic(participant, config.topic("stage_timing").name);
    transport::Reader<transport::AlignedScan> scans(in_topic, config.topicProfile("aligned_scan"), common.sensor_id);
    transport::Reader<transport::LabelledScan> feedback(fb_topic, config.topicProfile("labelled_scan"),
                                                        common.sensor_id);
    transport::Writer<transport::Volume4D> volumes(out_topic, config.topicProfile("volume"), common.sensor_id);
    transport::Writer<transport::StageTiming> timings(timing_topic, config.topicProfile("stage_timing"),
                                                      common.sensor_id);
    transport::WaitSet waitset(participant);
    waitset.attach(scans);
    waitset.attach(feedback);
    service::StageTimer timer("volume_sampler");
    service::SampleGuard guard("volume_sampler");
    std::deque<std::pair<transport::AlignedScan, Clock::time_point>> pending;
    std::set<FrameIndex> awaiting;  // frames sent on whose predictions the next volumes depend
    SequenceId awaiting_sequence;
    service::StagePublisher<transport::Volume4D> publisher(volumes, timings, common.publish_timing, 1,
                                                           stage_options.wait_for_readers_s);
    std::size_t late = 0, volume_points = 0;
    spdlog::info("ready: sensor {}, tau {}, feedback timeout {} ms", common.sensor_id, tau, timeout.count());

    const int rc = service::runMainLoop(
        shutdown, waitset,
        [&] {
          for (auto& fb : feedback.take(16)) {
            if (fb.header.sequence == awaiting_sequence) awaiting.erase(fb.header.frame);
            stage.setPredictions({fb.header.sequence, fb.header.frame}, service::toPredictions(fb));
          }
          for (auto& s : scans.take(8)) pending.emplace_back(std::move(s), Clock::now());
          while (!pending.empty()) {
            try {
              const auto& [msg, arrived] = pending.front();
              const FrameIndex f = msg.header.frame;
              std::size_t missing = 0;
              if (msg.header.sequence == awaiting_sequence)
                for (FrameIndex a : awaiting) missing += (a < f && f - a < tau) ? 1 : 0;
              const auto waited = Clock::now() - arrived;
              if (missing > 0 && waited < timeout) break;  // wait for the feedback (or the timeout)
              timer.received();
              if (missing > 0) {
                ++late;
                spdlog::warn("frame {}: predictions of {} past scan(s) not in after {} ms: window cut", f, missing,
                             timeout.count());
                transport::StageTiming t;
                t.header = msg.header;
                t.stage = "volume_sampler.feedback_late";
                t.processing_ms = std::chrono::duration<double, std::milli>(waited).count();
                timings.write(t);
              }
              const volume::Volume volume = stage.build(service::toAlignedScan(msg));
              if (msg.header.sequence != awaiting_sequence) awaiting.clear();
              awaiting_sequence = msg.header.sequence;
              awaiting.insert(f);
              while (!awaiting.empty() && *awaiting.begin() + tau <= f) awaiting.erase(awaiting.begin());
              auto out = service::toVolumeMessage(volume, msg.header);
              const auto timing = timer.finish(out.header);
              publisher.publish(out, timing, service::payloadBytes(out));
              volume_points += volume.size();
              spdlog::debug("frame {}: volume of {} scans, {} points", f, out.num_scans, volume.size());
              pending.pop_front();
              // The next scan's wait starts when it reaches the head: a burst queued behind a slow
              // frame must not time out for the time it spent queued.
              if (!pending.empty()) pending.front().second = std::max(pending.front().second, Clock::now());
            } catch (const Error& e) {  // a bad scan is dropped; the service goes on
              guard.drop(scans.topicName(), pending.front().first.header.sequence, pending.front().first.header.frame,
                         e);
              pending.pop_front();
            }
          }
          return true;
        },
        std::chrono::milliseconds(std::clamp<long>(stage_options.feedback_timeout_ms / 4, 1, 50)));
    spdlog::info("processed {} frames ({} with late feedback); mean volume {} points, {} bytes published per frame",
                 publisher.frames(), late, publisher.frames() ? volume_points / publisher.frames() : 0,
                 publisher.bytesPerFrame());
    return rc;
  } catch (const Error& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
}
