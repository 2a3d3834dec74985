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
  checkpoint: model/cpu_small.pt
  threads: 2
  device: cpu
