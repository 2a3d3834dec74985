#pragma once
#include <cstddef>
#include <cstdint>

namespace pls4d::clustering {

struct ClusteringOptions;

// The network's outputs over one 4D volume, borrowed (not copied): N points, row-major arrays.
// Only the fields the chosen options use need be set.
struct ClusterInput {
  std::size_t num_points = 0;
  const float* xyz = nullptr;         // N x 3, world coordinates in metres
  const float* time = nullptr;        // N, scan offset (0 = current scan, 1..tau-1 older)
  const float* embedding = nullptr;   // N x embedding_dim, learned embedding
  std::size_t embedding_dim = 0;
  // N x (embedding_dim + 4): variances of the embedding dims, then of x, y, z, t (the
  // reference network's layout of its 256 + 4 variance outputs).
  const float* variance = nullptr;
  const float* objectness = nullptr;  // N, in [0, 1]
  const std::uint8_t* semantic = nullptr;  // N, predicted learning class (things are 1..8)
  // N, or null: the row of point i in embedding and variance, read for thing points only (rows
  // sent for the things alone). Null: row i. With rows set, embedding and variance may be null
  // when no point is a thing; the caller checks that every thing's row is in them.
  const std::uint32_t* row = nullptr;

  std::size_t varianceStride() const { return embedding_dim + 4; }
  std::size_t rowOf(std::size_t i) const { return row != nullptr ? row[i] : i; }
};

// Throws pls4d::Error(kInvalidArgument) naming the field when a pointer the options need is
// missing or the embedding has no dimensions although it is used.
void validate(const ClusterInput& input, const ClusteringOptions& options);

}  // namespace pls4d::clustering
