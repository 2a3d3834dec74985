// inference: Volume4D -> NetworkOutput through pipeline::CreateInferenceBackend (the network,
// or the oracle, which reads the volume points' ground truth from pls4d/ground_truth).
#include <malloc.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <deque>
#include <map>

#include "pls4d/core/error.hpp"
#include "pls4d/core/paths.hpp"
#include "pls4d/model/blas_kernels.hpp"
#include "pls4d/pipeline/inference_backend.hpp"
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

namespace {

// Volume::labels of an oracle volume: the raw label of each point's source; false while a
// frame's ground truth has not arrived.
bool fillLabels(volume::Volume& v, const std::map<FrameIndex, std::vector<std::uint32_t>>& gt) {
  v.labels.resize(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) {
    const auto it = gt.find(v.source_frame[i]);
    if (it == gt.end()) return false;
    if (v.source_index[i] >= it->second.size())
      throw Error(ErrorCode::kMismatch, "ground_truth frame " + std::to_string(v.source_frame[i]),
                  "fewer labels than the volume's source index " + std::to_string(v.source_index[i]));
    v.labels[i] = it->second[v.source_index[i]];
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  pls4d::model::useFastBlasKernels(argv);  // before anything else: it may re-execute the process
  // glibc would map and unmap every large tensor buffer (environment notes: page faults dominate).
  mallopt(M_MMAP_MAX, 0);
  mallopt(M_TRIM_THRESHOLD, -1);
  mallopt(M_TOP_PAD, 256 << 20);
  service::ShutdownWatcher shutdown;  // before any thread
  CLI::App app{"inference: per-point network outputs of pls4d/volume, on pls4d/network_output"};
  service::CommonCli cli;
  service::addCommonOptions(app, cli);
  std::string pipeline_file = configPath("pipeline.yaml"), stage_file = configPath("stage_services.yaml");
  std::string backend, checkpoint;
  app.add_option("--pipeline-config", pipeline_file, "pipeline YAML (backend, checkpoint, threads)")
      ->capture_default_str();
  app.add_option("--stage-config", stage_file, "stage services YAML")->capture_default_str();
  app.add_option("--backend", backend, "override the config's backend: network | oracle");
  app.add_option("--checkpoint", checkpoint, "override the config's model checkpoint");
  CLI11_PARSE(app, argc, argv);
  try {
    const auto common = service::resolveCommonOptions(cli);
    service::setupLogging("inference", common.log_level);
    auto options = pipeline::loadPipelineOptions(pipeline_file);
    if (!backend.empty()) options.backend = pipeline::parseBackend(backend, "--backend");
    if (!checkpoint.empty()) options.checkpoint = checkpoint;
    const auto stage_options = service::loadStageServiceOptions(stage_file);
    const LabelConfig labels = LabelConfig::load(options.label_config);
    const auto model = pipeline::CreateInferenceBackend(options, labels);
    const bool oracle = options.backend == pipeline::BackendKind::kOracle;

    transport::prepareTransport();
    transport::Participant participant(common.domain);
    const auto config = transport::loadDefaultTransportConfig();
    transport::Topic<transport::Volume4D> in_topic(participant, config.topic("volume").name);
    transport::Topic<transport::GroundTruthLabels> gt_topic(participant, config.topic("ground_truth").name);
    transport::Topic<transport::NetworkOutput> out_topic(participant, config.topic("network_output").name);
    transport::Topic<transport::StageTiming> timing_topic(participant, config.topic("stage_timing").name);
    transport::Reader<transport::Volume4D> volumes(in_topic, config.topicProfile("volume"), common.sensor_id);
    std::optional<transport::Reader<transport::GroundTruthLabels>> truth;
    if (oracle) truth.emplace(gt_topic, config.topicProfile("ground_truth"), common.sensor_id);
    transport::Writer<transport::NetworkOutput> outputs(out_topic, config.topicProfile("network_output"),
                                                        common.sensor_id);
    transport::Writer<transport::StageTiming> timings(timing_topic, config.topicProfile("stage_timing"),
                                                      common.sensor_id);
    transport::WaitSet waitset(participant);
    waitset.attach(volumes);
    if (truth) waitset.attach(*truth);
    service::StageTimer timer("inference");
    service::SampleGuard guard("inference");
    std::map<FrameIndex, std::vector<std::uint32_t>> gt;  // ground truth of the current sequence
    SequenceId gt_sequence;
    std::deque<std::pair<transport::Volume4D, Clock::time_point>> pending;
    service::StagePublisher<transport::NetworkOutput> publisher(outputs, timings, common.publish_timing, 1,
                                                                stage_options.wait_for_readers_s);
    spdlog::info("ready: sensor {}, backend {}", common.sensor_id, pipeline::toString(options.backend));

    const int rc = service::runMainLoop(
        shutdown, waitset,
        [&] {
          if (truth) {
            for (auto& g : truth->take(16)) {
              if (g.header.sequence != gt_sequence) gt.clear();
              gt_sequence = g.header.sequence;
              gt[g.header.frame] = std::move(g.labels);
            }
          }
          for (auto& v : volumes.take(4)) pending.emplace_back(std::move(v), Clock::now());
          while (!pending.empty()) {
            try {
              const auto& [msg, arrived] = pending.front();
              volume::Volume volume = service::toVolume(msg);
              if (oracle && (msg.header.sequence != gt_sequence || !fillLabels(volume, gt))) {
                if (Clock::now() - arrived < std::chrono::milliseconds(stage_options.ground_truth_timeout_ms)) break;
                throw Error(ErrorCode::kMismatch, "pls4d/ground_truth",
                            "oracle backend: no ground truth for the volume of frame " +
                                std::to_string(msg.header.frame) + " after " +
                                std::to_string(stage_options.ground_truth_timeout_ms) + " ms");
              }
              timer.received();
              const model::NetworkOutput result = model->infer(volume);
              auto out = service::toOutputMessage(volume, result, msg.header);
              const auto timing = timer.finish(out.header);
              publisher.publish(out, timing, service::payloadBytes(out));
              // Past scans stay in later windows for tau - 1 frames; older ground truth is dropped.
              const FrameIndex f = msg.header.frame;
              while (!gt.empty() && gt.begin()->first + 16 < f) gt.erase(gt.begin());
              pending.pop_front();
            } catch (const Error& e) {  // a bad volume is dropped; the service goes on
              guard.drop(volumes.topicName(), pending.front().first.header.sequence, pending.front().first.header.frame,
                         e);
              pending.pop_front();
            }
          }
          return true;
        },
        std::chrono::milliseconds(50));
    spdlog::info("processed {} frames; {} bytes published per frame", publisher.frames(), publisher.bytesPerFrame());
    return rc;
  } catch (const Error& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
}
