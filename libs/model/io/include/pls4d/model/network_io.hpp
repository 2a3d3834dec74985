#pragma once
// The network's input and output as plain vectors: what the pipeline, the services and their
// messages exchange with the network, in a torch-free target (pls4d::model_io) so that none of
// them has to link LibTorch to hold them.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace pls4d::model {

// One 4D volume (current scan and past scans, in world coordinates).
struct NetworkInput {
  // Per point x, y, z, t interleaved (t = scan offset: 0 current, 1..3 older).
  std::vector<float> xyzt;
  // Per point its z in the current scan's sensor frame (the input feature [1, z]).
  std::vector<float> sensor_z;
  // Per point the sensor's remission, 0..1 (volume::Volume::remission / 255); only a model whose
  // inputs name it reads it, and refuses an input without it.
  std::vector<float> remission;
  std::size_t size() const { return sensor_z.size(); }
};

// The largest embedding an architecture may have (model::Architecture checks it): messages that
// carry embeddings are held to it too, since the dim sizes their arrays.
inline constexpr int kMaxEmbeddingDim = 4096;

// Per input point (same order as NetworkInput).
struct NetworkOutput {
  int embedding_dim = 0;                      // D
  std::vector<std::uint8_t> semantic;         // learning class 1..num_classes (never 0)
  std::vector<float> semantic_probability;    // softmax probability of that class
  std::vector<float> objectness;              // (0, 1)
  std::vector<float> embedding;               // rows x D, row-major
  std::vector<float> variance;                // rows x (D + 4), row-major, > 0
  // Empty: N rows, point i's embedding and variance are row i (the oracles). Otherwise N entries
  // naming each point's row: one row per level-0 voxel (the network with its embedding heads on
  // every voxel), or rows for the thing points (classes 1..8) alone, kNoRow elsewhere (the
  // network's: one per thing voxel; the tracker's message: one per thing point), which are all
  // the clustering reads.
  std::vector<std::uint32_t> row;
  static constexpr std::uint32_t kNoRow = 0xFFFFFFFFu;
  std::size_t size() const { return objectness.size(); }
  std::size_t rowOf(std::size_t i) const { return row.empty() ? i : row[i]; }
};

}  // namespace pls4d::model
