// public_output: the pipeline's result for other software. Joins each scan's points
// (pls4d/raw_scan) and pose (pls4d/scan_pose) with its labels (pls4d/labelled_scan) and publishes, through
// interop::PublicOutputBuilder (the call `pls4d run --publish` makes), the ROS 2-shaped
// rt/pls4d/labelled_points (sensor_msgs/PointCloud2) and rt/pls4d/instances, best effort
// (qos.yaml), so no outside subscriber can slow or change the pipeline. --record writes both to
// an MCAP file.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <memory>

#include "pls4d/alignment/transform_scan.hpp"
#include "pls4d/core/error.hpp"
#include "pls4d/core/paths.hpp"
#include "pls4d/interop/labelled_points_recorder.hpp"
#include "pls4d/interop/public_output.hpp"
#include "pls4d/pipeline/pipeline_options.hpp"
#include "pls4d/service/cpu_meter.hpp"
#include "pls4d/service/frame_join.hpp"
#include "pls4d/service/frame_log.hpp"
#include "pls4d/service/logging.hpp"
#include "pls4d/service/main_loop.hpp"
#include "pls4d/service/options.hpp"
#include "pls4d/service/sample_guard.hpp"
#include "pls4d/service/service_node.hpp"
#include "pls4d/service/status_reporter.hpp"
#include "pls4d/service/stage_messages.hpp"

using namespace pls4d;

namespace {

// The raw points as they came, NaN outside the pose's validity range, with the pose in the
// common frame: no round trip through world coordinates (the runner's --publish does the same).
interop::SensorFrameScan sensorFrameScan(const transport::RawScan& scan, const transport::ScanPose& pose) {
  const alignment::AlignmentOptions range = service::checkScanPose(scan, pose);
  interop::SensorFrameScan out;
  out.id = {pose.header.sequence, pose.header.frame};
  out.points = alignment::keepValidityRange(scan.cloud, range, out.invalid_points);
  out.pose_in_origin = alignment::poseInOrigin(pose.pose, pose.origin);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  service::ShutdownWatcher shutdown;  // before any thread
  CLI::App app{"public_output: publish labelled scans as rt/pls4d/labelled_points (ROS 2 PointCloud2) and "
               "rt/pls4d/instances, optionally recorded to MCAP"};
  service::CommonCli cli;
  service::addCommonOptions(app, cli);
  std::string pipeline_file = configPath("pipeline.yaml"), output_file = configPath("public_output.yaml");
  std::string record_file;
  std::size_t expect_frames = 0;
  app.add_option("--pipeline-config", pipeline_file, "pipeline YAML (label configuration)")->capture_default_str();
  app.add_option("--public-output-config", output_file, "public output YAML (frame_id, join buffer)")
      ->capture_default_str();
  app.add_option("--record", record_file, "also write both topics to this MCAP file (ROS 2 schemas, CDR)");
  app.add_option("--frames", expect_frames, "exit once this many scans were published (0 = run until a signal)");
  CLI11_PARSE(app, argc, argv);
  try {
    const auto common = service::resolveCommonOptions(cli);
    service::setupLogging("public_output", common.log_level);
    const LabelConfig labels = LabelConfig::load(pipeline::loadPipelineOptions(pipeline_file).label_config);
    const auto options = interop::loadPublicOutputOptions(output_file);
    interop::PublicOutputBuilder builder(labels, options);
    std::unique_ptr<interop::LabelledPointsRecorder> recorder;
    if (!record_file.empty()) recorder = std::make_unique<interop::LabelledPointsRecorder>(record_file);

    service::ServiceNode node(common);
    auto& raw = node.reader<transport::RawScan>("raw_scan");
    auto& poses = node.reader<transport::ScanPose>("scan_pose");
    auto& scans = node.reader<transport::LabelledScan>("labelled_scan");
    auto& points = node.writer<transport::PointCloud2>("labelled_points");
    auto& instances = node.writer<transport::InstanceArray>("instances");
    // The scan keeps its stamp (ns) beside it.
    using Scan = std::pair<interop::SensorFrameScan, std::int64_t>;
    const auto buffer = static_cast<std::size_t>(options.join_buffer_frames);
    service::FrameJoin<transport::RawScan, transport::ScanPose> placing(buffer);  // points + pose
    service::FrameJoin<Scan, std::vector<std::uint32_t>> join(buffer);          // scan + labels
    service::StatusReporter status(node, "public_output");  // pls4d status
    service::SampleGuard guard("public_output", &status);
    // What a restarted public_output is sent again (transient_local) was published already;
    // the count of scans published survives it too (--frames).
    const std::string state_file = service::stateFile(common.state_dir, "public_output", common.sensor_id);
    service::FrameLog log(state_file);
    std::size_t published = 0;
    service::CpuMeter cpu;
    if (log.restored()) {
      try {
        published = std::stoul(log.state());
      } catch (const std::exception&) {
        throw Error(ErrorCode::kFormat, state_file, "no count of published scans in it");
      }
    }
    bool recording_failed = false;
    spdlog::info("ready: sensor {}, publishing {} and {}{}", common.sensor_id, points.topicName(),
                 instances.topicName(), record_file.empty() ? "" : ", recording to " + record_file);
    status.ready();

    const auto publish = [&](const auto& pair) {
      const interop::PublicScan out = builder.build(pair.first.first, pair.second, pair.first.second);
      points.write(out.points);
      instances.write(out.instances);
      ++published;
      log.markDone({pair.key.first, pair.key.second, pair.first.second}, std::to_string(published));
      status.done(pair.key.first, pair.key.second, pair.first.second);
      cpu.frame();
      if (!recorder) return;
      try {
        recorder->record(out.points, out.instances, out.points.header.stamp.toNanoseconds());
      } catch (const Error& e) {  // e.g. a full disk: the topics go on, the recording stops
        spdlog::error("recording stopped at frame {} of sequence {}: {}", pair.key.second, pair.key.first, e.what());
        recorder.reset();
        recording_failed = true;
      }
    };
    const int rc = service::runMainLoop(shutdown, node.waitset(), [&] {
      const auto placed = [&](auto&& pair) {
        const auto& header = pair.second.header;
        guard.run(poses.topicName(), header.sequence, header.frame, [&] {
          if (auto scan = join.addFirst(pair.key, Scan{sensorFrameScan(pair.first, pair.second), header.sensor_stamp_ns}))
            publish(*scan);
        });
      };
      for (auto& msg : raw.take(4)) {
        if (service::alreadyDone(log, msg.header, raw.topicName())) continue;
        const auto key = std::make_pair(msg.header.sequence, msg.header.frame);
        if (auto pair = placing.addFirst(key, std::move(msg))) placed(*pair);
      }
      for (auto& msg : poses.take(4)) {
        if (service::alreadyDone(log, msg.header, poses.topicName())) continue;
        const auto key = std::make_pair(msg.header.sequence, msg.header.frame);
        if (auto pair = placing.addSecond(key, std::move(msg))) placed(*pair);
      }
      for (auto& msg : scans.take(4)) {
        if (service::alreadyDone(log, msg.header, scans.topicName())) continue;
        guard.run(scans.topicName(), msg.header.sequence, msg.header.frame, [&] {
          const auto key = std::make_pair(msg.header.sequence, msg.header.frame);
          if (auto pair = join.addSecond(key, service::toRawLabels(msg, labels))) publish(*pair);
        });
      }
      for (const auto& [sequence, frame] : placing.takeDropped())
        spdlog::warn("frame {} of sequence {} dropped from the public output: its points and its pose did not "
                     "both come within join_buffer_frames ({}) frames of each other (a stalled stage, or one lost)",
                     frame, sequence, options.join_buffer_frames);
      for (const auto& [sequence, frame] : join.takeDropped())
        spdlog::warn("frame {} of sequence {} dropped from the public output: its scan and its labels did not "
                     "both come within join_buffer_frames ({}) frames of each other (a stalled stage, or one lost)",
                     frame, sequence, options.join_buffer_frames);
      return expect_frames == 0 || published < expect_frames;
    });
    if (recorder) recorder->close();
    spdlog::info("published {} scans; cpu {:.1f} ms per frame", published, cpu.msPerFrame());
    if (recording_failed) spdlog::error("the recording {} is incomplete (left as {}.partial)", record_file, record_file);
    return recording_failed && rc == 0 ? 2 : rc;
  } catch (const Error& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
}
