#pragma once
#include "pls4d/model/network_io.hpp"
#include "pls4d/volume/volume.hpp"

namespace pls4d::pipeline {

// The network stage: per-point outputs for every point of a 4D volume. Two implementations:
// the oracle (oracle_backend.hpp, torch-free) and the network (network_backend.hpp, in
// pls4d::network_backend, the only pipeline target that links LibTorch).
class InferenceBackend {
 public:
  virtual ~InferenceBackend() = default;
  // Throws pls4d::Error on bad input (empty volume; the oracle needs Volume::labels).
  virtual model::NetworkOutput infer(const volume::Volume& volume) = 0;
  // Before the first volume: a pass that sets up what the backend sets up on first use, so that
  // the first real volume is not the slow one (the network; the oracle has nothing to warm).
  virtual void warmUp() {}
};

// The network's input for a volume: x, y, z, t, the current-sensor z and the remission (0..1)
// of each point.
model::NetworkInput networkInput(const volume::Volume& volume);

}  // namespace pls4d::pipeline
