#pragma once
// The torch-free entry point to the network for the pipeline and the services: load a
// checkpoint, run one 4D volume, get plain per-point vectors back (PIMPL keeps LibTorch out).
#include <memory>
#include <string>
#include <vector>

#include "pls4d/model/architecture.hpp"
#include "pls4d/model/network_io.hpp"

namespace pls4d::model {

struct InferenceOptions {
  // Torch/BLAS threads (configureRuntime is applied in-process at load).
  int threads = 2;
  // "cpu" or "cuda" / "cuda:N"; cuda without a CUDA build or device is a pls4d::Error.
  std::string device = "cpu";
  // true: the network grid-subsamples the input at the architecture's first_grid itself and
  // maps the results back to every input point; false: the input already is that subsampling.
  bool subsample_input = true;
  // Added to the semantic logits before the class is chosen, one per learning class 1..C
  // (architecture num_classes), or empty for none: the logit adjustment of the class prior
  // (pipeline::classPriorBias). The other heads do not read it.
  std::vector<float> class_logit_bias;
  // true: the bias picks the class among the things or among the stuff classes, whichever kind
  // the unbiased logits chose (the instances, which come from the thing points, stay as they
  // are); false: among all classes.
  bool bias_keeps_kind = true;
  // true: the embedding and variance heads run only on the level-0 voxels whose class is a thing
  // (learning classes 1..8), which is all the clustering and the tracker's message read: the
  // other points get NetworkOutput::kNoRow. false: on every voxel (the oracle of the semantic
  // head replaces the classes, so it needs them everywhere). Objectness is every point's either way.
  bool embedding_heads_on_things = true;
  // Test-time augmentation, 0-3: that many more passes over the volume mirrored (in y, in x,
  // in both), their class probabilities and objectness averaged with the first pass's; the
  // embedding and variance are the first pass's. Each pass costs a whole network's time.
  int test_time_flips = 0;
  // true: the decoder's nearest upsampling takes each point's parent voxel of the next level
  // instead of searching the nearest point there (PyramidOptions::upsample). The models trained
  // with the search; this saves its time at inference for a small change in the outputs (README).
  bool upsample_to_parent = false;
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
  // One pass over a stand-in volume of `points` points (a sensor's ground and walls), so that the
  // first real volume does not pay for what LibTorch, OpenMP and the allocator set up on first
  // use (about 100 ms on these machines: in the six services that first volume's lag stayed
  // with the next ones). Changes nothing the outputs depend on.
  void warmUp(std::size_t points = 150000) const;

  const Architecture& architecture() const;
  const InferenceOptions& options() const;

 private:
  struct Impl;
  explicit PanopticNetwork(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace pls4d::model
