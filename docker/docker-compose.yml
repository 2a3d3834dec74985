# The pls4d services for one sequence (docker/Dockerfile image), one container each. DDS stays on
# loopback: every service uses the host network and config/cyclonedds.xml pins Cyclone to `lo`.
#   scripts/container up --dataset /path/to/kitti --sequence 08       (podman-compose, as tested)
#   DATASET=/path/to/kitti SEQUENCE=08 FRAMES=4071 docker-compose -f docker/docker-compose.yml up
# FRAMES (the sequence's scan count) lets metrics_sink and public_output end by themselves; 0 or
# unset runs them until stopped.
# The consumers start first; scan_ingest waits for its readers (scan_ingest.wait_for_readers_s).
# A service that crashes is restarted and resumes from /out/state (service::FrameLog) and the
# transient_local topics. /out/state belongs to one run: clear it before the next.
version: "3.8"

x-service: &service
  image: pls4d:latest
  network_mode: host
  environment:
    PLS4D_CONFIG_DIR: /opt/pls4d/config
    PLS4D_STATE_DIR: /out/state
    CYCLONEDDS_URI: file:///opt/pls4d/config/cyclonedds.xml
    # For public_output's shell line (the compose file cannot drop an option when a value is
    # empty). ${RECORD}, not ${RECORD:-}: podman-compose 1.0.3 leaves an empty default unexpanded.
    FRAMES: ${FRAMES:-0}
    RECORD: ${RECORD}
  volumes:
    - ../config:/opt/pls4d/config:ro
    - ${DATASET:-../data}:/data:ro
    - ${OUT:-../out/compose}:/out
  stop_signal: SIGTERM
  # on-failure: a crash (or kill -9) restarts it, up to 3 times, so that an error of its own (a
  # bad file or flag, exit 2) does not loop; a clean exit (scan_ingest and the sink end by
  # themselves) is not restarted.
  restart: "on-failure:3"

services:
  metrics_sink:
    <<: *service
    command: ["metrics_sink", "--out", "/out", "--report-dir", "/out/metrics", "--frames", "${FRAMES:-0}"]
  # rt/pls4d/labelled_points and rt/pls4d/instances for ROS 2 nodes, rviz and Foxglove (best
  # effort: an outside subscriber never slows the pipeline); RECORD=/out/run.mcap records them.
  public_output:
    <<: *service
    command: ["sh", "-c", "exec public_output --frames $${FRAMES:-0} $${RECORD:+--record $$RECORD}"]  # $$: for the shell
    depends_on: [metrics_sink]
  tracker:
    <<: *service
    command: ["tracker"]
    depends_on: [public_output]
  inference:
    <<: *service
    command: ["inference"]
    depends_on: [tracker]
  volume_sampler:
    <<: *service
    command: ["volume_sampler"]
    depends_on: [inference]
  ego_align:
    <<: *service
    command: ["ego_align", "/data/sequences/${SEQUENCE:-08}"]
    depends_on: [volume_sampler]
  scan_ingest:
    <<: *service
    command: ["scan_ingest", "/data/sequences/${SEQUENCE:-08}"]
    depends_on: [ego_align]
