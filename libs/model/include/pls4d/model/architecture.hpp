#pragma once
// The network's architecture as a plain options struct; its values live in config/model/*.yaml
// (the single source of values), read by loadArchitecture. Torch-free: the CLI and the services
// include it.
#include <string>
#include <vector>

namespace pls4d::model {

// Encoder block kinds (paper Sec. 3.1, KPConv's KPFCNN). The decoder is derived: one
// nearest_upsample + unary (with skip concatenation) per strided block.
enum class BlockKind { kSimple, kResnetb, kResnetbStrided };

// What one input column of a level-0 voxel holds (its members' mean): the constant 1 (KPConv's),
// the height in the current scan's sensor frame (the reference's [1, z]), the sensor's remission
// (0..1, the KITTI .bin's fourth value, in 1/255 steps as the volume keeps it) or the scan offset
// t (0 current, 1.. older: the network can tell the current scan from the past ones).
enum class InputFeature { kOne, kSensorZ, kRemission, kTime };

struct Architecture {
  // Version of the YAML schema; a checkpoint stores it and refuses another.
  int format_version = 1;
  // Input features per point; `inputs` names them (YAML `inputs: [one, z, remission]`; without
  // it 1 means [one] and 2 [one, z], the reference's).
  int in_features = 2;
  std::vector<InputFeature> inputs{InputFeature::kOne, InputFeature::kSensorZ};
  // Semantic logits over learning classes 1..num_classes (class 0 is ignored, never predicted).
  int num_classes = 19;
  // Grid of level 0 in metres; each strided block doubles it.
  double first_grid = 0.06;
  // Convolution radius and kernel-point influence extent, in multiples of the level's grid.
  double conv_radius = 2.5;
  double kernel_extent = 1.2;
  int kernel_points = 15;
  // Neighbours kept per point (H) for each level; its length is the number of levels.
  std::vector<int> max_neighbors;
  // Width of the first block; each strided block doubles it.
  int first_features = 64;
  std::vector<BlockKind> encoder;
  // Width of the shared decoder feature f that all heads read.
  int feature_dim = 64;
  // Hidden width of each head's first unary.
  int head_features = 32;
  // Embedding dimensions D; the variance head has D + 4 outputs (embedding + x, y, z, t).
  int embedding_dim = 16;
  double bn_momentum = 0.02;
  double leaky_slope = 0.1;
  // Added to the ReLU variance so that the membership Gaussian never divides by zero.
  double variance_epsilon = 1e-3;

  bool reads(InputFeature f) const;
  int numLevels() const { return static_cast<int>(max_neighbors.size()); }
  int numStrided() const;
  // Grid, convolution radius and extent of level l, in metres.
  double grid(int level) const;
  double radius(int level) const { return conv_radius * grid(level); }
  double extent(int level) const { return kernel_extent * grid(level); }

  // The YAML text it was parsed from (kept in checkpoints).
  std::string yaml_text;
  std::string source;
};

// Throws pls4d::Error (kIo for a missing file, kConfig naming the file and the field at fault).
Architecture loadArchitecture(const std::string& path);
Architecture parseArchitecture(const std::string& yaml_text, const std::string& source);
// config/model/<name>.yaml (name "cpu_small" is the default).
Architecture loadShippedArchitecture(const std::string& name = "cpu_small");

// The first field in which two architectures differ ("" when equal); checkpoints use it to
// name a mismatch.
std::string firstDifference(const Architecture& a, const Architecture& b);
// Whether a checkpoint of `stored` can start a network of `wider`: the same but for inputs that
// `wider` appends after `stored`'s (fine-tuning with a new input, whose weights start at 0).
bool inputsWiden(const Architecture& stored, const Architecture& wider);
// What keeps fine-tuning from starting `target` with a checkpoint of `stored` (the first field,
// "" when nothing): the two may differ by appended inputs (inputsWiden) and by first_grid. Every
// length in the network is a multiple of its level's grid, so weights learnt on one grid start
// another (the kernel points are rescaled).
std::string fineTuneDifference(const Architecture& stored, const Architecture& target);

const char* toString(InputFeature feature);

const char* toString(BlockKind kind);

}  // namespace pls4d::model
