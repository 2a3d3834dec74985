# Options shared by every pls4d service (pls4d::service::loadCommonOptions); each can be
# overridden on the command line (--sensor, --domain, --log-level).
common:
  sensor_id: lidar       # message key and DDS partition served by this worker (<= 64 chars)
  domain: 0              # DDS domain id (tests use 17, bench_transport 23)
  log_level: info        # trace | debug | info | warn | error | off
  publish_timing: true   # publish a StageTiming per processed frame on pls4d/stage_timing
  state_dir: ""          # progress kept here lets a restarted service resume ("" = none; launch: OUT/state)
  status_period_ms: 1000 # each worker's status on pls4d/status (pls4d status), besides on changes (0 = changes only)
  # Memory a service frees goes back to the system, so its RSS stays flat (service::HeapRelease):
  heap_release_period_ms: 1000  # free heap pages returned this often (0 = never)
  # Free heap kept between those releases instead of returned at each free (0 = glibc's 128 kB):
  # a scan's buffers, freed and allocated again each frame, otherwise page-fault in again every
  # frame, which was 60% of ego_align's CPU on these machines (README, Figures).
  heap_keep_mb: 64
  # Blocks this large are mapped on their own (0 = glibc's dynamic threshold). 0: a fixed 128 kB
  # made every scan buffer a mmap and munmap (measured on real scans: the sampler 1.8x and the
  # tracker 2.3x slower, the network 1.3-2.5x).
  mmap_threshold_kb: 0
