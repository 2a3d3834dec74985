# The stage services of the streaming pipeline (services/volume_sampler, inference, tracker,
# metrics_sink); read by pls4d::service::loadStageServiceOptions. Every key is required but
# feedback_stall_timeout_ms and release_heap.
# Which stage configs they run comes from pipeline.yaml, as for `pls4d run`.
stage_services:
  # Before its first write a stage waits this long for a reader of its output (the launch
  # starts consumers first; lossless topics are volatile, so nothing written earlier is kept).
  wait_for_readers_s: 10.0
  # The sampler's window and the tracker's tracks need each stream's frames in order. A restarted
  # service is sent the last samples of its input again, and Cyclone may hand it a newer live
  # sample before the last of those (seen: 15, 18, 16, 17). A frame that skips ahead of the next
  # one expected waits this long for those before it; one that comes after its stream moved past
  # it goes on marked skipped (label 0 at the sink), never dropped silently.
  frame_gap_timeout_ms: 500
  volume_sampler:
    # How long the sampler holds a new scan for the predictions of the past scans of its window
    # (from pls4d/feedback). When they are late it builds the volume anyway, sampling those
    # past scans by stand-ins (volume.yaml missing_predictions; pipeline::VolumeStage), logs it
    # and publishes a StageTiming "volume_sampler.feedback_late".
    feedback_timeout_ms: 500
    # While no prediction arrives at all (the chain after the sampler has stopped: a service
    # died and is being restarted, which takes the DDS lease of 2 s plus its start-up), a scan
    # is held up to this long instead: stand-ins then would cost accuracy for good, waiting
    # costs only latency. Below feedback_timeout_ms it acts as that.
    feedback_stall_timeout_ms: 8000
    # Live sensor: when more than this many scans wait behind the one in hand (the chain is behind
    # the sensor), that one is skipped, so latency stays bounded instead of queueing. A skipped
    # scan still joins later volumes as a past scan (stand-ins) and goes down the chain marked
    # skipped (all points label 0, LabelledScan.skipped, counted in the sink's report). 0: never
    # skip, every scan gets its volume (replays and evaluation, where accuracy beats latency).
    max_backlog: 0
  inference:
    # Oracle backend only: how long a volume waits for the ground truth of its frames.
    ground_truth_timeout_ms: 5000
    # Whether inference follows services.yaml's heap release (fixed mmap threshold, malloc_trim)
    # as the other services do. No: LibTorch frees and allocates tens of MB per volume, and with
    # a fixed threshold each of those blocks is mapped and unmapped again (measured: the network
    # 1.3-2.5x slower); its RSS stays flat without (scripts/soak).
    release_heap: false
    # The network's threads in this service; 0: pipeline.yaml's `threads` (what `pls4d run` uses).
    # Only the network is multi-threaded: every other service is one worker thread (plus Cyclone's
    # mostly idle ones), so on 2 cores the chain's layout is inference's threads + five workers
    # (services/README.md, Performance: "Threads").
    threads: 0
  metrics_sink:
    # A frame still missing this long after a later frame of its sequence arrived is reported
    # as lost (by number, in the log and the report, which then says it is incomplete); with
    # --frames N, frames that never come after the last one are given up this long after it.
    lost_frame_timeout_ms: 15000
