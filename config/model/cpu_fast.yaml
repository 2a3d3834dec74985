# cpu_small with a coarser level 0 (0.30 m instead of 0.15 m): about half the level-0 points, so
# the pyramid and the forward take about half as long (README, "The real-time budget"); the same
# widths and parameters. A candidate default for the 100 ms scan budget, if cross-validation
# shows it as accurate (scripts/crossval --model cpu_fast).
architecture:
  format_version: 1
  in_features: 2            # [1, z], z in the current scan's sensor frame
  num_classes: 19
  first_grid: 0.30          # m
  conv_radius: 2.5          # x grid of the level
  kernel_extent: 1.2        # x grid of the level
  kernel_points: 15
  max_neighbors: [16, 16, 16, 16]
  first_features: 16        # 16, 32, 64, 128
  encoder: [simple, resnetb, resnetb_strided, resnetb, resnetb_strided, resnetb, resnetb_strided, resnetb]
  feature_dim: 32
  head_features: 32
  embedding_dim: 8
  bn_momentum: 0.02
  leaky_slope: 0.1
  variance_epsilon: 0.001
