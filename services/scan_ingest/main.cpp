// scan_ingest: replays SemanticKITTI-layout sequences, one after another, as RawScan (and
// GroundTruthLabels) at a fixed rate, or at pipeline pace: a window of frames ahead of the tracker
// (ReplayWindow).
#include <algorithm>
#include <chrono>
#include <vector>
#include <optional>
#include <thread>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "ingest_options.hpp"
#include "replay_start.hpp"
#include "replay_window.hpp"
#include "pls4d/core/error.hpp"
#include "pls4d/core/paths.hpp"
#include "pls4d/interop/public_output_options.hpp"
#include "pls4d/kitti/sequence.hpp"
#include "pls4d/service/cpu_meter.hpp"
#include "pls4d/service/frame_log.hpp"
#include "pls4d/service/logging.hpp"
#include "pls4d/service/options.hpp"
#include "pls4d/service/sample_guard.hpp"
#include "pls4d/service/service_node.hpp"
#include "pls4d/service/shutdown.hpp"
#include "pls4d/service/stage_timer.hpp"
#include "pls4d/service/status_reporter.hpp"

using namespace pls4d;

int main(int argc, char** argv) {
  service::ShutdownWatcher shutdown;  // before any thread
  CLI::App app{"scan_ingest: replay SemanticKITTI sequences, one after another, onto pls4d/raw_scan"};
  service::CommonCli cli;
  service::addCommonOptions(app, cli);
  std::vector<std::string> sequence_dirs;
  std::string options_file = configPath("scan_ingest.yaml");
  double rate = -1.0;
  int gt_readers = -1;
  app.add_option("sequences", sequence_dirs, "ROOT/sequences/NN folders, replayed in this order")->required();
  app.add_option("--ingest-config", options_file, "scan_ingest YAML");
  app.add_option("--rate", rate, "Hz; 0 = as fast as the pipeline takes it (default from YAML)");
  app.add_option("--ground-truth-readers", gt_readers,
                 "readers of pls4d/ground_truth to wait for (default from YAML; 2 with the oracle)");
  int raw_readers = -1;
  std::string output_file = configPath("public_output.yaml");
  app.add_option("--raw-scan-readers", raw_readers,
                 "readers of pls4d/raw_scan to wait for (default: ego_align, volume_sampler, and public_output "
                 "when --public-output-config enables it)");
  app.add_option("--public-output-config", output_file, "public output YAML: whether public_output reads the scans")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  try {
    const auto common = service::resolveCommonOptions(cli);
    auto options = scan_ingest::loadIngestOptions(options_file);
    if (rate >= 0.0) options.rate_hz = rate;
    if (gt_readers >= 0) options.ground_truth_readers = gt_readers;
    service::setupLogging("scan_ingest", common.log_level);
    std::vector<kitti::Sequence> sequences;
    std::size_t total_frames = 0;
    for (const auto& dir : sequence_dirs) {
      sequences.push_back(kitti::Sequence::open(dir));
      total_frames += sequences.back().size();
    }
    // The ground truth goes out when every sequence has labels, or for none of them: its readers
    // (the sink, the oracle) wait for the labels of each frame.
    const bool has_labels = std::all_of(sequences.begin(), sequences.end(), [](const auto& q) { return q.hasLabels(); });

    service::ServiceNode node(common);
    auto& scans = node.writer<transport::RawScan>("raw_scan");
    auto& labels = node.writer<transport::GroundTruthLabels>("ground_truth");
    auto& timings = node.writer<transport::StageTiming>("stage_timing");
    service::StatusReporter status(node, "scan_ingest");  // pls4d status; "starting" until readers match
    // At pipeline pace, the trackers' statuses say how far the chain has got (ReplayWindow).
    auto& statuses = node.reader<transport::ServiceStatus>("status");
    const auto wait = std::chrono::milliseconds(static_cast<long>(options.wait_for_readers_s * 1000));
    // Discovery is asynchronous: every consumer must have matched before the first frame, or
    // the frame is lost on these volatile topics (the oracle then fails on missing ground truth).
    // Waited for in slices so that SIGTERM during the wait still ends the process at once.
    const bool gt = options.publish_ground_truth && has_labels && options.ground_truth_readers > 0;
    // The points go out once: ego_align reads them for the pose, the sampler and public_output
    // to move them by it.
    if (raw_readers < 0) raw_readers = 2 + (interop::loadPublicOutputOptions(output_file).enabled ? 1 : 0);
    const auto deadline = std::chrono::steady_clock::now() + wait;
    const auto matched = [&] {
      return scans.matchedReaders() >= std::max(raw_readers, 1) && (!gt || labels.matchedReaders() >= options.ground_truth_readers);
    };
    while (!matched() && !shutdown.requested() && std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    if (shutdown.requested()) return 0;
    if (scans.matchedReaders() == 0) {  // nothing would receive a scan: not a success
      throw Error(ErrorCode::kTransport, scans.topicName(),
                  "no reader matched within " + std::to_string(options.wait_for_readers_s) +
                      " s (is ego_align running on this domain and sensor?)");
    }
    if (!matched())
      spdlog::warn("{} of {} reader(s) on {} and {} of {} on {}: publishing anyway", scans.matchedReaders(),
                   raw_readers, scans.topicName(), labels.matchedReaders(), gt ? options.ground_truth_readers : 0,
                   labels.topicName());
    std::string names;
    for (const auto& q : sequences) names += (names.empty() ? "" : ", ") + q.id();
    spdlog::info("replaying {} frames of sequence{} {} at {}", total_frames, sequences.size() > 1 ? "s" : "", names,
                 options.rate_hz > 0 ? std::to_string(options.rate_hz) + " Hz" : std::string("pipeline pace"));
    status.ready();
    service::StageTimer timer("scan_ingest");
    service::SampleGuard guard("scan_ingest", &status);
    // Each frame is logged (with its stamp) before it is sent. A restarted scan_ingest sends
    // the last logged frame again with the same stamp (a reader that has it skips it, one that
    // missed it processes it) and goes on from there.
    const std::string state_file = service::stateFile(common.state_dir, "scan_ingest", common.sensor_id);
    service::FrameLog log(state_file);
    std::vector<std::pair<SequenceId, std::size_t>> stream;
    for (const auto& q : sequences) stream.emplace_back(q.id(), q.size());
    std::optional<service::LoggedFrame> resend = log.last();
    const scan_ingest::ReplayStart start = scan_ingest::replayStart(
        stream, resend ? std::make_optional(std::make_pair(resend->sequence, resend->frame)) : std::nullopt);
    const std::size_t first_sequence = start.sequence;
    std::size_t first = start.frame;
    if (start.resend) {
      spdlog::info("resuming from {}: sequence {} frame {} again, then on", state_file, resend->sequence, first);
    } else {
      resend.reset();
    }
    // While a reader is gone (its service died and is restarting) the replay waits for it,
    // up to wait_for_readers_s, instead of sending into the void.
    const auto waitForReaders = [&] {
      if (matched()) return;
      spdlog::warn("a reader of {} or {} is gone; waiting up to {} s", scans.topicName(), labels.topicName(),
                   options.wait_for_readers_s);
      const auto until = std::chrono::steady_clock::now() + wait;
      while (!matched() && !shutdown.requested() && std::chrono::steady_clock::now() < until)
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    };
    auto next = std::chrono::steady_clock::now();
    std::size_t raw_bytes = 0, gt_bytes = 0, written = 0;  // DDS payload, for the closing line
    service::CpuMeter cpu;
    for (std::size_t q = first_sequence; q < sequences.size() && !shutdown.requested(); ++q) {
      const kitti::Sequence& sequence = sequences[q];
      if (q > first_sequence) {  // only the resumed sequence starts within and resends a frame
        first = 0;
        resend.reset();
      }
      scan_ingest::ReplayWindow window(options.rate_hz > 0 ? 0 : static_cast<std::size_t>(options.max_in_flight),
                                       std::chrono::milliseconds(options.max_in_flight_wait_ms),
                                       static_cast<FrameIndex>(first));
      // A tracker's last frame counts only if this replay sent it (its stamp is this run's, or the
      // resent frame's): a tracker still up from an earlier replay of the same sequence reports
      // frames this one has not sent yet.
      const std::int64_t own_stamps_from = resend ? resend->stamp_ns : service::nowNs();
      const auto trackerProgress = [&] {
        scan_ingest::TrackerProgress p;
        for (const auto& s : statuses.readInstances()) {
          const auto& m = s.message;
          if (!s.alive || m.service != "tracker" || m.header.sensor_id != common.sensor_id || m.state == "stopping")
            continue;
          p.alive = true;
          if (m.header.sequence == sequence.id() && m.header.sensor_stamp_ns >= own_stamps_from &&
              (!p.finished || m.header.frame > *p.finished))
            p.finished = m.header.frame;
        }
        return p;
      };
      for (std::size_t i = first; i < sequence.size() && !shutdown.requested(); ++i) {
        if (options.rate_hz > 0) {
          std::this_thread::sleep_until(next);
          next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(
              std::chrono::duration<double>(1.0 / options.rate_hz));
        } else {
          const std::size_t forced = window.forced();
          while (!shutdown.requested() &&
                 !window.allows(static_cast<FrameIndex>(i), trackerProgress(), std::chrono::steady_clock::now()))
            std::this_thread::sleep_for(std::chrono::milliseconds(2));
          if (shutdown.requested()) break;
          if (window.forced() > forced)
            spdlog::warn("frame {}: sent although {} or more frames are in flight: no tracker finished a frame for {} ms",
                         i, options.max_in_flight, options.max_in_flight_wait_ms);
        }
        // A frame that cannot be read (a truncated .bin, a bad .label) is dropped, named in the
        // log; the replay goes on, and the metrics sink reports the frame as lost.
        guard.run(scans.topicName(), sequence.id(), static_cast<FrameIndex>(i), [&] {
          timer.received();
          transport::RawScan scan;
          scan.header.sensor_id = common.sensor_id;
          scan.header.sequence = sequence.id();
          scan.header.frame = static_cast<FrameIndex>(i);
          scan.header.sensor_stamp_ns = service::nowNs();  // a replay: acquisition is now
          if (resend && resend->frame == i) scan.header.sensor_stamp_ns = resend->stamp_ns;
          scan.cloud = sequence.scan(i);
          transport::GroundTruthLabels gt;
          if (options.publish_ground_truth && has_labels) gt.labels = sequence.labels(i);
          if (!resend || resend->frame != i) log.markDone(service::frameOf(scan.header));
          waitForReaders();
          if (!gt.labels.empty()) {
            gt.header = scan.header;
            labels.write(gt);
          }
          const auto timing = timer.finish(scan.header);
          scans.write(scan);
          raw_bytes += (scan.cloud.raw().size() + scan.cloud.time().size()) * sizeof(float);
          gt_bytes += gt.labels.size() * sizeof(std::uint32_t);
          ++written;
          if (common.publish_timing) timings.write(timing);
          status.done(scan.header);
          cpu.frame();
        });
      }
    }
    const std::size_t w = std::max<std::size_t>(written, 1);
    spdlog::info("done; {} of {} frames sent; {} bytes published per frame (raw_scan {}, ground_truth {}); cpu {:.1f} ms "
                 "per frame",
                 total_frames - guard.dropped(), total_frames, (raw_bytes + gt_bytes) / w, raw_bytes / w,
                 gt_bytes / w, cpu.msPerFrame());
    return 0;
  } catch (const Error& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
}
