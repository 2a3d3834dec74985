#pragma once
// Options of the trainer (paper Sec. 3.1, as the 4D-PLS reference code trains); values live
// in config/train.yaml, read by loadTrainConfig. Torch-free.
#include <cstdint>
#include <string>

#include "pls4d/model/loss_options.hpp"

namespace pls4d::model {

// What a training volume's past scans are sampled by (importance sampling: p ~ objectness + 0.1).
enum class PastScanSampling {
  // Ground-truth objectness (the reference code): past points lie on the true objects.
  kGroundTruth,
  // The network's own objectness and classes of that scan, from the last training crop that held
  // it as the current scan (ground truth until one did): past points lie where the network
  // believes objects are, as in the inference chain, whose sampler reads the predictions made
  // when a scan was current.
  kOwnPredictions,
};

struct TrainConfig {
  // Architecture YAML: a path, or a name under config/model/ ("cpu_small").
  std::string model = "cpu_small";

  // SGD as the reference (momentum 0.98, weight decay 1e-3, gradient clipping by value) but lr
  // 2e-3 instead of 1e-2: one crop per step here, several per batch in the reference.
  double learning_rate = 2e-3;
  double momentum = 0.98;
  double weight_decay = 1e-3;
  double gradient_clip = 100.0;
  // Learning rate multiplied by this every 1000 iterations (reference: 0.1^(1/150) per epoch).
  double lr_decay_per_1000 = 0.9;

  int iterations = 20000;
  // The first iterations train only cross-entropy + objectness (the pre-training phase).
  int pretrain_iterations = 2000;

  // 4D volumes as in training: tau scans, past points drawn with p ~ ground-truth objectness + 0.1.
  int tau = 4;
  double objectness_sigma = 1.0;  // m
  PastScanSampling past_scan_sampling = PastScanSampling::kGroundTruth;
  // Class-balanced crops: a sphere of this radius around a point of a class drawn uniformly
  // among the classes present in the volume.
  double sphere_radius = 6.0;  // m
  int max_points = 20000;      // cap after subsampling (random subset beyond it)

  // Augmentation.
  bool rotate_z = true;
  double scale_min = 0.8;  // anisotropic, per axis
  double scale_max = 1.2;
  bool flip_x = true;
  double noise_sigma = 0.001;  // m
  // Per crop, each point is dropped with a probability drawn in [0, point_dropout].
  double point_dropout = 0.0;
  // LiDAR-aware copy-paste (copy_paste.hpp): per volume, up to this many thing instances of
  // other training scans pasted in; 0 = off.
  int copy_paste_instances = 0;
  // Scene mixing (scene_mix.hpp): the probability that a volume's azimuth sector of width
  // uniform in [min, max] degrees is replaced by another training sequence's volume there
  // (its sensor on this one's, headings aligned); 0 = off.
  double scene_mix = 0.0;
  double scene_mix_min_width_deg = 90.0;
  double scene_mix_max_width_deg = 180.0;

  LossOptions losses;

  int log_every = 10;
  int validate_every = 500;
  int checkpoint_every = 500;
  int validation_volumes = 8;  // volumes of the validation sequences per validation
  int threads = 2;
  std::uint64_t seed = 42;

  std::string source;  // file it came from
};

// "ground_truth" | "own_predictions"; throws pls4d::Error (kConfig) naming `where` otherwise.
PastScanSampling parsePastScanSampling(const std::string& text, const std::string& where);
const char* toString(PastScanSampling sampling);

// Throws pls4d::Error (kIo, kConfig naming the file and the field).
TrainConfig loadTrainConfig(const std::string& path);
TrainConfig parseTrainConfig(const std::string& yaml_text, const std::string& source);
// Resolves TrainConfig::model to a file path.
std::string modelConfigPath(const TrainConfig& config);

}  // namespace pls4d::model
