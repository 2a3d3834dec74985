# Persistent instance ids across 4D volumes (paper Sec. 3.1 "Inference", supplementary
# "Tracking") and the tracking-by-detection baseline of Table 4.
# Read by pls4d::tracking::loadTrackerOptions; every key is required.
tracking:
  # association: IoU on the scans two volumes share; kalman: single-scan instances + Kalman MOT.
  tracker: association
  # An instance with fewer points than this in a scan is written as instance 0 in that scan.
  min_output_points: 25
  # First track id; above 20 so the reference MOTSA/PTQ evaluator (ids past 4D-PLS's offset
  # of 20 are instances) and `pls4d eval --metrics mots` count every track.
  first_track_id: 21
  association:
    min_iou: 0.3              # a match needs IoU > this (0.3 chosen on the cross-validation folds; 0.5 in the reference)
    min_previous_points: 25   # previous instance needs > this many shared points
    min_current_points: 50    # current instance needs > this many shared points
    max_age: 5                # steps a track survives without a match
    # > 0: an instance that overlap left unmatched takes the nearest unmatched track whose last
    # centroid is within this many metres (0: overlap alone, as the paper and the reference).
    # 3 chosen on the cross-validation folds.
    centroid_gate_m: 3.0
  kalman:
    gate_m: 3.0               # max centroid distance (m) prediction -> detection (3 chosen on the cross-validation folds)
    min_hits: 1               # updates before a track is confirmed (birth; 1 chosen on the cross-validation folds)
    max_age: 5                # steps without a match before a track ends (death)
    min_detection_points: 25  # current-scan points an instance needs to be a detection
    process_noise_position: 0.1
    process_noise_velocity: 0.1
    process_noise_extent: 0.01
    measurement_noise_position: 0.1
    measurement_noise_extent: 0.1
    initial_velocity_variance: 10.0
