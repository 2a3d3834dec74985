# 4D point cloud formation (paper Sec. 3.1, supplementary Sec. A). The single source of values
# for pls4d::alignment::AlignmentOptions and pls4d::volume::VolumeOptions (see their headers).
alignment:
  # Largest |R^T R - I| entry and |det R - 1| accepted in a pose (poses.txt has 6 digits).
  rotation_tolerance: 1.0e-4
  # Validity range of a point, metres from the sensor (HDL-64E: about 0.9 to 120 m). A point
  # outside it, or not finite, is dropped and counted per scan (log, metrics): it takes no part
  # in the volume, the network or the clustering, and is labelled 0 (unlabeled).
  min_range: 0.9
  max_range: 120.0

volume:
  # Which past points join the current scan: thing | importance | decay | stride. thing scores
  # higher with the small CPU model on the cross-validation folds, but makes larger volumes and
  # takes nothing from past scans without predictions (README, "Settings chosen on the folds").
  strategy: importance
  # Scans per volume, current one included (1..8; the paper's best is 4).
  tau: 4
  # Share of each past scan's points (within radius) that importance sampling keeps.
  ratio: 0.1
  # Added to objectness for the sampling weight: p ~ objectness + offset.
  offset: 0.1
  # Past points farther than this from the current sensor are dropped [m].
  radius: 51.0
  # Most past points the thing strategy keeps in one volume (random subset beyond).
  thing_budget: 60000
  # Grid of the joint subsampling, the network's first level [m].
  voxel_size: 0.06
  # Seed of the sampling; equal seeds give equal volumes.
  seed: 42
  # inference: sample with predictions; training: with ground truth, as many points per past
  # scan as it has ground-truth thing points.
  mode: inference
  # Sigma of the ground-truth objectness Gaussian [m].
  objectness_sigma: 1.0
  # A past scan whose predictions are late (the chain is behind) still joins the volume, sampled
  # by: nearest (objectness and class of the nearest point of the nearest-in-time scan of the
  # window that has predictions; uniform when none has) | uniform (every point alike).
  missing_predictions: nearest
