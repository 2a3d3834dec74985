# scan_ingest (services/scan_ingest): replay of a SemanticKITTI-layout sequence.
scan_ingest:
  rate_hz: 10.0               # the LiDAR's 10 Hz; 0 = as fast as the pipeline takes it
  wait_for_readers_s: 10.0    # wait for a raw_scan reader before the first frame
  publish_ground_truth: true  # publish labels/ on pls4d/ground_truth when present
