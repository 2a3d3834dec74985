# The paper's KPFCNN for SemanticKITTI (Sec. 3.1 and the reference configuration): first grid
# 0.06 m, 5 levels, per level two resnetb then a strided block, 256-d shared feature.
# For GPUs; far too heavy for the CPU service (use cpu_small.yaml there).
architecture:
  format_version: 1
  in_features: 2
  num_classes: 19
  first_grid: 0.06
  conv_radius: 2.5
  kernel_extent: 1.2
  kernel_points: 15
  max_neighbors: [40, 40, 40, 40, 40]
  first_features: 128
  encoder: [simple, resnetb, resnetb_strided,
            resnetb, resnetb, resnetb_strided,
            resnetb, resnetb, resnetb_strided,
            resnetb, resnetb, resnetb_strided,
            resnetb, resnetb]
  feature_dim: 256
  head_features: 256
  embedding_dim: 256        # the reference uses f itself (256-d) as the embedding
  bn_momentum: 0.02
  leaky_slope: 0.1
  variance_epsilon: 0.00001
