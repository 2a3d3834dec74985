# Training of the panoptic network (pls4d train). Field meanings:
# libs/model/include/pls4d/model/train_config.hpp. Optimiser and losses as the reference code.
train:
  model: cpu_small          # config/model/<name>.yaml or a path
  learning_rate: 0.002      # reference 0.01 with batches of several crops; one crop per step is stable at 0.002
  momentum: 0.98
  weight_decay: 0.001
  gradient_clip: 100.0      # by value
  lr_decay_per_1000: 0.9
  iterations: 16000
  pretrain_iterations: 1500 # cross-entropy + objectness only
  tau: 4                    # scans per 4D volume
  objectness_sigma: 1.0     # m, ground-truth objectness Gaussian
  past_scan_sampling: ground_truth  # what past scans are sampled by: ground_truth (reference) | own_predictions (the network's, as the chain)
  sphere_radius: 25.0       # m, class-balanced crop: ~14k voxels of a 4-scan volume (batch norm sees volume-like statistics)
  max_points: 20000         # per crop after subsampling
  rotate_z: true
  scale_min: 0.8
  scale_max: 1.2
  flip_x: true
  noise_sigma: 0.001        # m
  point_dropout: 0.3        # per crop, each point dropped with a probability drawn in [0, 0.3]
  copy_paste_instances: 4   # per volume, up to 4 thing instances of other scans pasted in (LiDAR-aware, occlusion both ways)
  scene_mix: 0.0            # probability per volume that an azimuth sector (90-180 deg) comes from another sequence's volume (PolarMix); 0 = off
  scene_mix_min_width_deg: 90
  scene_mix_max_width_deg: 180
  log_every: 10
  validate_every: 1000
  checkpoint_every: 500
  validation_volumes: 8
  threads: 2
  seed: 42
losses:
  objectness_weight: 1.0
  instance_weight: 0.1
  variance_weight: 0.01
  objectness_positive_weight: 100.0
  seed_objectness: 0.9
  class_weighting: inverse_sqrt_frequency  # cross-entropy weights from the training labels' class shares (none | inverse_sqrt_frequency)
  max_class_weight: 10.0
