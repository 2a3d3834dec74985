# scan_ingest (services/scan_ingest): replay of a SemanticKITTI-layout sequence.
scan_ingest:
  rate_hz: 10.0               # the LiDAR's 10 Hz; 0 = as fast as the pipeline takes it
  wait_for_readers_s: 10.0    # wait for a raw_scan reader before the first frame
  publish_ground_truth: true  # publish labels/ on pls4d/ground_truth when present
  # readers of pls4d/ground_truth to wait for before the first frame (within wait_for_readers_s):
  # metrics_sink; scripts/launch passes --ground-truth-readers 2 for the oracle (+ inference)
  ground_truth_readers: 1
