# The public, ROS 2-shaped output (pls4d::interop::loadPublicOutputOptions), written by the
# public_output service and by `pls4d run --publish/--record`. Topic names and QoS are in
# qos.yaml (topics labelled_points, instances); ROS_DOMAIN_ID is the service's --domain.
public_output:
  # The chain counts public_output among the readers of raw_scan, scan_pose and labelled_scan,
  # so no frame is written before it matched; false when it does not run.
  enabled: true
  # std_msgs/Header.frame_id of rt/pls4d/labelled_points and rt/pls4d/instances (the points are
  # in the scan's own sensor frame).
  frame_id: velodyne
  # public_output holds at most this many scans (and poses) while their labels are on the way;
  # older ones are dropped with a warning. A chain that keeps up is a handful of frames deep, but
  # a lossless replay (max_backlog 0) of a chain slower than the sensor falls behind for as long
  # as it runs: `cpu_small` over the 8 real sequences at 10 Hz ended 7 s (70 frames) behind, and
  # with 32 public_output lost the scans of the later sequences. 100 frames (10 s at 10 Hz, about
  # 200 MB of held 2 MB scans at worst) covers such replays; a live sensor skips scans instead.
  join_buffer_frames: 100
  # A track unseen for more than this many frames gets no velocity on its next scan.
  velocity_max_gap_frames: 2
  # Seconds between scans, for the instances' velocities (frame numbers give the time: a replay
  # stamps scans when it sends them). 0.1037: the mean of times.txt over the 8 real sequences.
  scan_period_s: 0.1037
