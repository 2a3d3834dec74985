# cpu_small on a 0.25 m level 0: stage 1 (synthetic pre-training) of the 0.25 m candidate
# cpu_small_remission_25cm, so that its folds start from weights learnt on their own grid.
# Field meanings: libs/model/include/pls4d/model/architecture.hpp.
architecture:
  format_version: 1
  in_features: 2            # [1, z], z in the current scan's sensor frame
  num_classes: 19           # logits over learning classes 1..19; class 0 is ignored
  first_grid: 0.25          # m; the volume must be grid-subsampled at this size (reference 0.06)
  conv_radius: 2.5          # x grid of the level
  kernel_extent: 1.2        # x grid of the level
  kernel_points: 15
  max_neighbors: [16, 16, 16, 16]   # H per level; 4 levels = 3 strided blocks + 1
  first_features: 16        # doubles at each strided block: 16, 32, 64, 128
  encoder: [simple, resnetb, resnetb_strided, resnetb, resnetb_strided, resnetb, resnetb_strided, resnetb]
  feature_dim: 32           # shared decoder feature f read by all heads
  head_features: 32
  embedding_dim: 8          # D; variance has D + 4 outputs
  bn_momentum: 0.02
  leaky_slope: 0.1
  variance_epsilon: 0.001
