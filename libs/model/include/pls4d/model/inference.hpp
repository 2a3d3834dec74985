#pragma once
// The torch-free entry point to the network for the pipeline and the services: load a
// checkpoint, run one 4D volume, get plain per-point vectors back (PIMPL keeps LibTorch out).
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "pls4d/model/architecture.hpp"

namespace pls4d::model {

struct InferenceOptions {
  // Torch/BLAS threads (configureRuntime is applied in-process at load).
  int threads = 2;
  // "cpu" or "cuda" / "cuda:N"; cuda without a CUDA build or device is a pls4d::Error.
  std::string device = "cpu";
  // true: the network grid-subsamples the input at the architecture's first_grid itself and
  // maps the results back to every input point; false: the input already is that subsampling.
  bool subsample_input = true;
};

// One 4D volume (current scan and past scans, in world coordinates).
struct NetworkInput {
  // Per point x, y, z, t interleaved (t = scan offset: 0 current, 1..3 older).
  std::vector<float> xyzt;
  // Per point its z in the current scan's sensor frame (the input feature [1, z]).
  std::vector<float> sensor_z;
  std::size_t size() const { return sensor_z.size(); }
};

// Per input point (same order as NetworkInput).
struct NetworkOutput {
  int embedding_dim = 0;                      // D
  std::vector<std::uint8_t> semantic;         // learning class 1..num_classes (never 0)
  std::vector<float> semantic_probability;    // softmax probability of that class
  std::vector<float> objectness;              // (0, 1)
  std::vector<float> embedding;               // N x D, row-major
  std::vector<float> variance;                // N x (D + 4), row-major, > 0
  std::size_t size() const { return objectness.size(); }
};

class PanopticNetwork {
 public:
  // Throws pls4d::Error: checkpoint errors (see checkpoint.hpp), kInvalidArgument for a bad
  // device or thread count.
  static PanopticNetwork load(const std::string& checkpoint, const InferenceOptions& options = {});

  PanopticNetwork(PanopticNetwork&&) noexcept;
  PanopticNetwork& operator=(PanopticNetwork&&) noexcept;
  ~PanopticNetwork();

  // Deterministic for a given thread count. Throws pls4d::Error (kInvalidArgument) for
  // mismatched sizes, an empty volume or non-finite values.
  NetworkOutput infer(const NetworkInput& input) const;

  const Architecture& architecture() const;
  const InferenceOptions& options() const;

 private:
  struct Impl;
  explicit PanopticNetwork(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace pls4d::model
