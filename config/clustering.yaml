# Inference clustering of a 4D volume (paper Sec. 3.1 "Inference"; supplementary "Clustering").
# Read by pls4d::clustering::loadClusteringOptions; every key is required.
clustering:
  # gaussian: exp(-1/2 sum_d (x_d - mu_d)^2 / s2_d) (paper Eq. 1, unnormalised);
  # reference_sum: sum_d exp(-(x_d - mu_d)^2 / (2 s2_d)) / sum_d s2_d (reference code's checkpoints).
  membership: gaussian
  # Parts of [embedding, x, y, z, t] in the membership (Table 3 ablation: xyz, xyzt, emb., emb.+xyzt).
  use_embedding: true
  use_xyz: true
  use_time: true
  # Stop seeding when the best remaining objectness is below this. 0.3 was chosen on the
  # cross-validation folds (README, "Settings chosen on the folds"): the small CPU model's
  # objectness is low on real instances, and 0.7 left most of them unseeded (LSTQ 24.7 vs 28.0).
  seed_min_objectness: 0.3
  # true: only current-scan points seed clusters (which still take in past points), so every
  # instance is anchored in the scan that is written out; false: seeds from any scan (the paper).
  # true chosen on the cross-validation folds (README, "Settings chosen on the folds").
  seeds_from_current_scan: true
  # Candidates with p >= this join the seed's cluster and leave the pool.
  membership_threshold: 0.5
  # Spatial gate around the seed, metres. 3.0 chosen on the cross-validation folds (the
  # reference's sqrt(20) = 4.47 let this model's weak embeddings merge neighbouring objects).
  gate_radius_m: 3.0
  # Smallest cluster kept, seed included.
  min_cluster_size: 2
  # Added to every variance (reference: 1e-5).
  variance_epsilon: 1.0e-5
