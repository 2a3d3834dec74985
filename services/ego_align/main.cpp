// ego_align: RawScan -> ScanPose. Poses come from each replayed sequence's poses.txt (the pose
// source of a SemanticKITTI replay); pls4d::alignment checks each and fixes the sequence's origin.
// The points are not sent again: the sampler and public_output move the raw scan by its pose.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstring>
#include <map>
#include <utility>

#include "pls4d/alignment/aligner.hpp"
#include "pls4d/core/error.hpp"
#include "pls4d/core/paths.hpp"
#include "pls4d/interop/public_output_options.hpp"
#include "pls4d/kitti/sequence.hpp"
#include "pls4d/service/frame_log.hpp"
#include "pls4d/service/logging.hpp"
#include "pls4d/service/main_loop.hpp"
#include "pls4d/service/options.hpp"
#include "pls4d/service/sample_guard.hpp"
#include "pls4d/service/service_node.hpp"
#include "pls4d/service/stage_publisher.hpp"
#include "pls4d/service/stage_timer.hpp"
#include "pls4d/service/status_reporter.hpp"

using namespace pls4d;

namespace {

// The state ego_align keeps: the origin of the sequence it aligns (sequence, x, y, z).
std::string encodeOrigin(const SequenceId& sequence, const Eigen::Vector3d& origin) {
  std::string s(reinterpret_cast<const char*>(origin.data()), 3 * sizeof(double));
  return s + sequence;
}

std::pair<SequenceId, Eigen::Vector3d> decodeOrigin(const std::string& state, const std::string& file) {
  if (state.size() < 3 * sizeof(double)) throw Error(ErrorCode::kFormat, file, "state too short for an origin");
  Eigen::Vector3d origin;
  std::memcpy(origin.data(), state.data(), 3 * sizeof(double));
  return {state.substr(3 * sizeof(double)), origin};
}

}  // namespace

int main(int argc, char** argv) {
  service::ShutdownWatcher shutdown;  // before any thread
  CLI::App app{"ego_align: the pose of each pls4d/raw_scan in its sequence's common frame, on pls4d/scan_pose"};
  service::CommonCli cli;
  service::addCommonOptions(app, cli);
  std::vector<std::string> sequence_dirs;
  std::string alignment_file = configPath("volume.yaml");
  bool identity_poses = false;
  app.add_option("sequences", sequence_dirs, "ROOT/sequences/NN folders with poses.txt and calib.txt (those replayed)")
      ->required();
  app.add_option("--alignment-config", alignment_file, "YAML with section `alignment`");
  app.add_flag("--identity-poses", identity_poses,
               "align a sequence without poses.txt with identity poses (a static sensor); otherwise an error");
  // Same role as stage_services.yaml's wait_for_readers_s; a flag, so ego_align needs none of
  // the stage services' configuration for one number.
  double wait_s = 10.0;
  app.add_option("--wait-for-readers-s", wait_s,
                 "wait this long for the pls4d/scan_pose readers before the first write")
      ->capture_default_str();
  std::string output_file = configPath("public_output.yaml");
  app.add_option("--public-output-config", output_file,
                 "public output YAML: when enabled, public_output is a second reader to wait for")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  try {
    const auto common = service::resolveCommonOptions(cli);
    service::setupLogging("ego_align", common.log_level);
    const auto options = alignment::loadAlignmentOptions(alignment_file);
    // The poses of each sequence replayed, by its id: a scan is moved by its own sequence's poses.
    std::map<SequenceId, alignment::PoseTable> poses;
    std::string names;
    for (const auto& dir : sequence_dirs) {
      const auto sequence = kitti::Sequence::open(dir);
      poses.emplace(sequence.id(), alignment::PoseTable(sequence.posesForAlignment(identity_poses),
                                                        (sequence.dir() / "poses.txt").string(), options.rotation_tolerance));
      names += (names.empty() ? "" : ", ") + sequence.dir().string();
    }
    const auto posesOf = [&](const SequenceId& id) -> const alignment::PoseTable& {
      const auto it = poses.find(id);
      if (it == poses.end())
        throw Error(ErrorCode::kMismatch, "pls4d/raw_scan: header.sequence",
                    "sequence '" + id + "' is not one ego_align has poses for (" + names + ")");
      return it->second;
    };
    alignment::Aligner aligner(options);

    service::ServiceNode node(common);
    auto& scans = node.reader<transport::RawScan>("raw_scan");
    auto& poses_out = node.writer<transport::ScanPose>("scan_pose");
    auto& timings = node.writer<transport::StageTiming>("stage_timing");
    service::StageTimer timer("ego_align");
    service::StatusReporter status(node, "ego_align");  // pls4d status
    service::SampleGuard guard("ego_align", &status);
    // Discovery is asynchronous: a pose written before the sampler (and public_output) matched
    // would be lost.
    const int readers = 1 + (interop::loadPublicOutputOptions(output_file).enabled ? 1 : 0);
    service::StagePublisher<transport::ScanPose> publisher(poses_out, timings, common.publish_timing, readers, wait_s);
    // The origin of the sequence is saved with each frame: a restarted ego_align keeps it, so
    // its scans stay in the frame of those it published before.
    const std::string state_file = service::stateFile(common.state_dir, "ego_align", common.sensor_id);
    service::FrameLog log(state_file);
    if (log.restored() && !log.state().empty()) {
      const auto [seq, origin] = decodeOrigin(log.state(), state_file);
      aligner.restoreOrigin(seq, origin);
      spdlog::info("resumed from {}: sequence {} keeps its origin", state_file, seq);
    }
    spdlog::info("aligning sensor {} with the poses of {}", common.sensor_id, names);
    status.ready();
    const int rc = service::runMainLoop(shutdown, node.waitset(), [&] {
      for (auto& scan : scans.take(4)) {
        if (service::alreadyDone(log, scan.header, scans.topicName())) continue;
        guard.run(scans.topicName(), scan.header.sequence, scan.header.frame, [&] {
          timer.received();
          const FrameId id{scan.header.sequence, scan.header.frame};
          transport::ScanPose out;
          out.pose = posesOf(id.sequence).at(id.frame);
          out.origin = aligner.locate(id, out.pose);
          out.min_range = aligner.options().min_range;
          out.max_range = aligner.options().max_range;
          out.header = std::move(scan.header);
          const auto timing = timer.finish(out.header);
          publisher.publish(out, timing, sizeof(double) * (12 + 3 + 2));
          log.markDone(service::frameOf(out.header), encodeOrigin(aligner.originSequence(), aligner.origin()));
          status.done(out.header);
        });
      }
      return true;
    });
    spdlog::info("processed {} frames; {} bytes published per frame; cpu {:.1f} ms per frame", publisher.frames(),
                 publisher.bytesPerFrame(), publisher.cpuMsPerFrame());
    return rc;
  } catch (const Error& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
}
