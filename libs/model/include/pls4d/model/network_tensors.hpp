#pragma once
// What the network's heads produce for every point of level 0 (model code only: includes torch).
#include <torch/torch.h>

namespace pls4d::model {

struct NetworkTensors {
  torch::Tensor semantic_logits;  // [N, num_classes] over learning classes 1..num_classes
  torch::Tensor objectness;       // [N] in (0, 1) (sigmoid)
  torch::Tensor embedding;        // [N, D]
  torch::Tensor variance;         // [N, D + 4] > 0 (ReLU + epsilon), for [embedding, x, y, z, t]
};

}  // namespace pls4d::model
