// inference: Volume4D -> NetworkOutput through pipeline::CreateInferenceBackend (the network,
// or the oracle, which reads the volume points' ground truth from pls4d/ground_truth), and the
// sampler's feedback (pipeline::currentScanPredictions) at once, before the tracker's turn: the
// sampler builds the next volume while the tracker clusters this one.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <chrono>

#include "pls4d/core/error.hpp"
#include "pls4d/core/paths.hpp"
#include "pls4d/model/blas_kernels.hpp"
#include "pls4d/pipeline/ground_truth_buffer.hpp"
#include "pls4d/pipeline/head_of_line_queue.hpp"
#include "pls4d/pipeline/network_backend.hpp"
#include "pls4d/pipeline/scan_feedback.hpp"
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

int main(int argc, char** argv) {
  pls4d::model::useFastTensorRuntime(argv);  // before anything else: it may re-execute the process
  service::ShutdownWatcher shutdown;  // before any thread
  CLI::App app{"inference: per-point network outputs of pls4d/volume, on pls4d/network_output, and the "
               "current scan's predictions for the sampler, on pls4d/feedback"};
  service::CommonCli cli;
  service::addCommonOptions(app, cli);
  std::string pipeline_file = configPath("pipeline.yaml"), stage_file = configPath("stage_services.yaml");
  std::string backend, checkpoint;
  app.add_option("--pipeline-config", pipeline_file, "pipeline YAML (backend, checkpoint, threads)")
      ->capture_default_str();
  app.add_option("--stage-config", stage_file, "stage services YAML")->capture_default_str();
  app.add_option("--backend", backend, "override the config's backend: network | oracle | oracle:semantic | oracle:objectness | oracle:embedding");
  app.add_option("--checkpoint", checkpoint, "override the config's model checkpoint");
  CLI11_PARSE(app, argc, argv);
  try {
    auto common = service::resolveCommonOptions(cli);
    service::setupLogging("inference", common.log_level);
    auto options = pipeline::loadPipelineOptions(pipeline_file);
    if (!backend.empty()) options.backend = pipeline::parseBackend(backend, "--backend");
    if (!checkpoint.empty()) options.checkpoint = checkpoint;
    const auto stage_options = service::loadStageServiceOptions(stage_file);
    if (stage_options.inference_threads > 0) options.threads = stage_options.inference_threads;
    const LabelConfig labels = LabelConfig::load(options.label_config);
    const auto model = pipeline::CreateInferenceBackend(options, labels);
    {
      // Before the readers exist (and before "ready"): the first scan must not pay for it.
      const auto t0 = std::chrono::steady_clock::now();
      model->warmUp();
      spdlog::info("backend warmed up in {:.0f} ms",
                   std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    }
    const bool oracle = pipeline::needsGroundTruth(options.backend);  // reads pls4d/ground_truth
    // Variance rows go to the tracker for its seed candidates alone (the same clustering.yaml).
    const service::SeedCandidates seeds = service::seedCandidatesOf(options.clustering);

    if (!stage_options.inference_release_heap) {  // the model runtime's policy (stage_services.yaml)
      common.mmap_threshold_kb = 0;
      common.heap_release_period_ms = 0;
      common.heap_keep_mb = 0;  // configureRuntime() already keeps the whole heap
    }
    service::ServiceNode node(common);
    auto& volumes = node.reader<transport::Volume4D>("volume");
    transport::Reader<transport::GroundTruthLabels>* truth =
        oracle ? &node.reader<transport::GroundTruthLabels>("ground_truth") : nullptr;
    auto& outputs = node.writer<transport::NetworkOutput>("network_output");
    auto& feedback = node.writer<transport::ScanFeedback>("feedback");
    auto& timings = node.writer<transport::StageTiming>("stage_timing");
    service::StageTimer timer("inference");
    service::StatusReporter status(node, "inference");  // pls4d status
    service::SampleGuard guard("inference", &status);
    pipeline::GroundTruthBuffer gt;  // the oracle's labels of the current sequence's recent frames
    pipeline::HeadOfLineQueue<transport::Volume4D> pending;
    const auto gt_timeout = std::chrono::milliseconds(stage_options.ground_truth_timeout_ms);
    service::StagePublisher<transport::NetworkOutput> publisher(outputs, timings, common.publish_timing, 1,
                                                                stage_options.wait_for_readers_s);
    // The feedback's timing is the network output's.
    service::StagePublisher<transport::ScanFeedback> feedback_publisher(feedback, timings, false, 1,
                                                                        stage_options.wait_for_readers_s);
    service::FrameLog log(service::stateFile(common.state_dir, "inference", common.sensor_id));
    spdlog::info("ready: sensor {}, backend {}", common.sensor_id, pipeline::toString(options.backend));
    status.ready();

    const int rc = service::runMainLoop(
        shutdown, node.waitset(),
        [&] {
          if (truth) {
            for (auto& g : truth->take(16)) gt.add(g.header.sequence, g.header.frame, std::move(g.labels));
          }
          // In sensor-stamp order: a restarted worker may be sent a volume before older ones.
          for (auto& v : volumes.take(4)) {
            if (!service::alreadyDone(log, v.header, volumes.topicName()))
              pending.insert(std::move(v), Clock::now(), service::stampedBefore<transport::Volume4D>);
          }
          while (!pending.empty()) {
            const auto& msg = pending.front();
            if (service::alreadyDone(log, msg.header, volumes.topicName())) {  // queued twice
              pending.pop(Clock::now());
              continue;
            }
            if (msg.skipped) {  // the sampler skipped this scan: passed on marked, no network pass
              guard.run(volumes.topicName(), msg.header.sequence, msg.header.frame, [&] {
                timer.received();
                feedback_publisher.publishUntimed(service::skippedFeedbackMessage(msg));
                auto out = service::skippedOutputMessage(msg);
                const auto timing = timer.finish(out.header);
                publisher.publish(out, timing, 0);
                log.markDone(service::frameOf(out.header));
                status.done(out.header);
              });
              pending.pop(Clock::now());
              continue;
            }
            try {
              volume::Volume volume = service::toVolume(msg);
              if (oracle && !gt.fill(msg.header.sequence, volume)) {
                if (pending.waited(Clock::now()) < gt_timeout) break;
                throw Error(ErrorCode::kMismatch, "pls4d/ground_truth",
                            "oracle backend: no ground truth for the volume of frame " +
                                std::to_string(msg.header.frame) + " after " + std::to_string(gt_timeout.count()) +
                                " ms");
              }
              timer.received();
              status.busy();
              const model::NetworkOutput result = model->infer(volume);
              // The sampler first: the next volume waits for it; the tracker does not.
              const auto fb = service::toFeedbackMessage(pipeline::currentScanPredictions(volume, result), msg.header);
              feedback_publisher.publishUntimed(fb, service::payloadBytes(fb));
              auto out = service::toOutputMessage(volume, result, msg.header, seeds);
              const auto timing = timer.finish(out.header);
              publisher.publish(out, timing, service::payloadBytes(out));
              log.markDone(service::frameOf(out.header));
              status.idle();
              status.done(out.header);
              // Past scans stay in later windows for tau - 1 frames; older ground truth is dropped.
              gt.forgetBefore(msg.header.frame, 16);
            } catch (const Error& e) {  // a bad volume is dropped; the service goes on
              guard.drop(volumes.topicName(), msg.header.sequence, msg.header.frame, e);
            }
            pending.pop(Clock::now());
          }
          return true;
        },
        std::chrono::milliseconds(50));
    spdlog::info("processed {} frames; {} bytes published per frame (network_output {}, feedback {}); cpu {:.1f} ms per frame",
                 publisher.frames(), publisher.bytesPerFrame() + feedback_publisher.bytesPerFrame(),
                 publisher.bytesPerFrame(), feedback_publisher.bytesPerFrame(), publisher.cpuMsPerFrame());
    return rc;
  } catch (const Error& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
}
