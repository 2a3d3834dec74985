# The all-in-one runner and the services: which configuration each stage reads.
# Paths are relative to this file's folder.
pipeline:
  labels: semantic-kitti.yaml
  volume: volume.yaml          # sections alignment and volume
  clustering: clustering.yaml
  tracking: tracking.yaml
  # network: the trained model below; oracle: outputs made from ground truth (an upper bound
  # of everything but the network, for diagnosis; needs labelled input).
  backend: network
  checkpoint: model/cpu_small_remission.pt
  # Strength of the class prior in the network's semantic decision: each class's logit plus
  # class_prior x log(its share of SemanticKITTI's points, the labels' content). Training is
  # class-balanced, so without it the network paints rare classes that are not in the scene.
  # 0: the network's argmax. Chosen on the cross-validation folds (README).
  class_prior: 0.0
  # within_kind: the prior picks the class among the things or among the stuff classes, as the
  # network chose the kind (its instances stay as they are); all: among all classes.
  class_prior_scope: within_kind
  # Test-time augmentation, 0-3: the network runs that many more times on the volume mirrored
  # (in y, in x, in both) and averages the class probabilities and objectness. Each pass costs
  # the network's whole time again; 0 is the real-time default (README, "The shipped model").
  test_time_flips: 0
  # The decoder's nearest upsampling: nearest searches each point's nearest point of the coarser
  # level (as the models trained); parent takes the coarser voxel it fell into, with no search
  # (the network 0.8-0.96x on a country scan; LSTQ on the cross-validation folds -0.2 at tau 4:
  # README, "The real-time budget").
  upsample: parent
  threads: 2
  device: cpu
