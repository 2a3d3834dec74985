# A tiny network for tests and quick overfitting checks (not for real data).
architecture:
  format_version: 1
  in_features: 2
  num_classes: 19
  first_grid: 0.25
  conv_radius: 2.5
  kernel_extent: 1.2
  kernel_points: 15
  max_neighbors: [12, 12]
  first_features: 16
  encoder: [simple, resnetb, resnetb_strided, resnetb]
  feature_dim: 16
  head_features: 16
  embedding_dim: 4
  bn_momentum: 0.02
  leaky_slope: 0.1
  variance_epsilon: 0.001
