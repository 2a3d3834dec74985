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

struct Architecture {
  // Version of the YAML schema; a checkpoint stores it and refuses another.
  int format_version = 1;
  // Input features per point: [1, z] (z in the current scan's sensor frame).
  int in_features = 2;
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

const char* toString(BlockKind kind);

}  // namespace pls4d::model
