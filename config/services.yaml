# Options shared by every pls4d service (pls4d::service::loadCommonOptions); each can be
# overridden on the command line (--sensor, --domain, --log-level).
common:
  sensor_id: lidar       # message key and DDS partition served by this worker (<= 64 chars)
  domain: 0              # DDS domain id (tests use 17, bench_transport 23)
  log_level: info        # trace | debug | info | warn | error | off
  publish_timing: true   # publish a StageTiming per processed frame on pls4d/stage_timing
  state_dir: ""          # progress kept here lets a restarted service resume ("" = none; launch: OUT/state)
