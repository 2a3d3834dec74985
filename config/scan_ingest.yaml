# scan_ingest (services/scan_ingest): replay of a SemanticKITTI-layout sequence.
scan_ingest:
  rate_hz: 10.0               # the LiDAR's 10 Hz; 0 = as fast as the pipeline takes it
  wait_for_readers_s: 10.0    # wait for a raw_scan reader before the first frame
  publish_ground_truth: true  # publish labels/ on pls4d/ground_truth when present
  # readers of pls4d/ground_truth to wait for before the first frame (within wait_for_readers_s):
  # metrics_sink; scripts/launch passes --ground-truth-readers 2 for the oracle (+ inference)
  ground_truth_readers: 1
  # rate_hz 0 only: at most this many frames sent ahead of the last frame a tracker finished
  # (read from pls4d/status), so that no reader of the chain fills up: 8, half of what a
  # lossless reader holds (qos.yaml), the other half being the history a restarted reader is
  # sent. 0: no window (the topics' backpressure alone). Until a live tracker is seen: no window.
  max_in_flight: 8
  # a full window waits this long for a tracker to finish a frame, then sends the next anyway
  # (the chain dropped the frames in flight, or its tracker is gone or slow to come back)
  max_in_flight_wait_ms: 5000
