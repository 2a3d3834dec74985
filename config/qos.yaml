# pls4d QoS profiles and topics (read by pls4d::transport::loadTransportConfig).
#
# Profile fields:
#   reliability: reliable | best_effort
#   history: keep_all | keep_last (keep_last needs depth)
#   depth: samples kept per instance with keep_last
#   max_samples, max_instances, max_samples_per_instance: resource limits (-1 = unlimited);
#     reliable keep_all must be bounded: a full reader makes the writer block (backpressure)
#   max_blocking_time_ms: how long a reliable write may block before it fails
#   durability: volatile | transient_local
#   durable_depth: transient_local only: samples per instance kept for a reader that joins late
#     (at most a reader's max_samples_per_instance, or max_samples: a late reader gets no more)
#   liveliness_lease_ms: automatic liveliness lease; a writer silent that long (its process
#     killed or frozen) is declared not alive at its readers (0 = never, Cyclone's default)
profiles:
  # The lossless pipeline: nothing dropped, a slow stage stalls its producer. Each writer keeps
  # its last 8 samples for a reader that joins late: a service restarted after a crash gets
  # back what it had taken but not finished, and the window of past scans it needs. A reader
  # holds twice that: one whose cache is full of that history when a new sample comes was
  # seen to lose the new one for good (Cyclone 0.10).
  lossless:
    reliability: reliable
    history: keep_all
    max_samples: 16
    max_instances: 4
    max_samples_per_instance: 16
    max_blocking_time_ms: 10000
    durability: transient_local
    durable_depth: 8
  # Sensor-style mirrors (visualisation, monitoring): newest data, never blocks the pipeline.
  sensor:
    reliability: best_effort
    history: keep_last
    depth: 5
    durability: volatile
  # The public output for other software (ROS 2 nodes, rviz, Foxglove): the newest scan only,
  # never blocking. A slow, stuck or dead subscriber changes nothing in the pipeline. For a
  # recorder that must not miss a scan: reliability: reliable, history: keep_all with limits;
  # then a subscriber that stops reading stalls public_output and, through its lossless inputs,
  # the pipeline (prefer public_output --record, which never waits for anyone).
  public:
    reliability: best_effort
    history: keep_last
    depth: 1
    durability: volatile
  # Small reports (timings, metrics): reliable, a late joiner gets the latest few.
  report:
    reliability: reliable
    history: keep_last
    depth: 20
    max_blocking_time_ms: 100
    durability: transient_local
  # Health (pls4d status): the newest status of each worker, to a reader that joins at any time;
  # a worker that stops showing signs of life for 3 s turns not-alive at once at every reader.
  status:
    reliability: reliable
    history: keep_last
    depth: 1
    max_blocking_time_ms: 100
    durability: transient_local
    liveliness_lease_ms: 3000

# Logical topic -> DDS topic name and profile. Keys: sensor_id in every pls4d message;
# partitions: the sensor id, except where partitioned: false (the ROS 2-shaped outputs, named
# rt/<ROS topic> as rmw_cyclonedds names them, in the default partition, without keys).
topics:
  raw_scan:       {name: pls4d/raw_scan,       profile: lossless}
  scan_pose:      {name: pls4d/scan_pose,      profile: lossless}
  ground_truth:   {name: pls4d/ground_truth,   profile: lossless}
  volume:         {name: pls4d/volume,         profile: lossless}
  network_output: {name: pls4d/network_output, profile: lossless}
  labelled_scan:  {name: pls4d/labelled_scan,  profile: lossless}
  feedback:       {name: pls4d/feedback,       profile: lossless}
  metrics:        {name: pls4d/metrics,        profile: report}
  stage_timing:   {name: pls4d/stage_timing,   profile: report}
  # Every sensor's workers in one place (the key names the sensor), so pls4d status sees all.
  status:         {name: pls4d/status,         profile: status, partitioned: false}
  labelled_points: {name: rt/pls4d/labelled_points, profile: public, partitioned: false}
  instances:       {name: rt/pls4d/instances,       profile: public, partitioned: false}
