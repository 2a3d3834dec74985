# Who may publish and subscribe what, per identity: the source of the signed permissions
# documents scripts/security writes (one per identity). Topic names as in config/qos.yaml.
# Everything not listed is denied.
identities:
  scan_ingest:
    # pls4d/status: at --rate 0 the replay window paces on the trackers' progress
    subscribe: [pls4d/status]
    publish: [pls4d/raw_scan, pls4d/ground_truth, pls4d/stage_timing, pls4d/status]
  ego_align:
    subscribe: [pls4d/raw_scan]
    publish: [pls4d/scan_pose, pls4d/stage_timing, pls4d/status]
  volume_sampler:
    subscribe: [pls4d/raw_scan, pls4d/scan_pose, pls4d/feedback]
    publish: [pls4d/volume, pls4d/stage_timing, pls4d/status]
  inference:
    subscribe: [pls4d/volume, pls4d/ground_truth]
    publish: [pls4d/network_output, pls4d/feedback, pls4d/stage_timing, pls4d/status]
  tracker:
    subscribe: [pls4d/network_output]
    publish: [pls4d/labelled_scan, pls4d/stage_timing, pls4d/status]
  metrics_sink:
    subscribe: [pls4d/labelled_scan, pls4d/ground_truth, pls4d/stage_timing]
    publish: [pls4d/metrics, pls4d/status]
  public_output:
    subscribe: [pls4d/raw_scan, pls4d/scan_pose, pls4d/labelled_scan]
    publish: [rt/pls4d/labelled_points, rt/pls4d/instances, pls4d/status]
  # An operator's tools: pls4d status, dashboards of metrics and timings.
  monitor:
    subscribe: [pls4d/status, pls4d/metrics, pls4d/stage_timing]
