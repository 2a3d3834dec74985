# cpu_fast reading the sensor's remission besides [1, z] (a candidate default for the 100 ms scan
# budget): cpu_fast's coarser level 0 (0.30 m) with cpu_small_remission's inputs. Field meanings:
# libs/model/include/pls4d/model/architecture.hpp.
architecture:
  format_version: 1
  inputs: [one, z, remission]   # z in the current scan's sensor frame; remission 0..1 as the .bin holds it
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
