#pragma once
#include <string>

namespace pls4d::service {

// Options of the stage services; values in config/stage_services.yaml.
struct StageServiceOptions {
  double wait_for_readers_s = 10.0;     // wait for a reader of the output before the first write
  // sampler, tracker: how long a frame that skips ahead of the next one expected waits for those
  // before it (a restarted reader may be sent them after it; service::FrameOrder). 0: never.
  int frame_gap_timeout_ms = 500;
  int feedback_timeout_ms = 500;        // sampler: wait for past scans' predictions, then use stand-ins
  int feedback_stall_timeout_ms = 8000;  // sampler: the same wait while no prediction arrives at all
  // sampler, live sensors: when more than this many scans wait behind the one in hand, that one is
  // skipped (marked down the chain), so latency stays bounded. 0: never skip (replays, evaluation).
  int max_backlog = 0;
  int ground_truth_timeout_ms = 5000;   // inference (oracle): wait for the frames' ground truth
  // inference: follow services.yaml's heap policy (common.mmap_threshold_kb, heap_release_period_ms).
  // Off by default: LibTorch allocates and frees tens of MB per volume, and a fixed mmap threshold
  // makes each of those blocks a mmap and munmap (measured: the network 1.3-2.5x slower).
  bool inference_release_heap = false;
  // inference: the network's threads in the service (0: pipeline.yaml's `threads`, which the
  // all-in-one runner uses). In the chain five other services share the cores.
  int inference_threads = 0;
  int lost_frame_timeout_ms = 5000;     // metrics_sink: a frame missing this long is lost
};

// Section `stage_services`. Error(kIo) for a missing file, Error(kConfig) naming
// "<file>: stage_services.<field>" for missing, unknown or out-of-range values.
StageServiceOptions loadStageServiceOptions(const std::string& path);

}  // namespace pls4d::service
