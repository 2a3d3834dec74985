#pragma once
// Training losses of the paper (Sec. 3.1) as the 4D-PLS reference code computes them. Model
// code only: includes torch.
#include <cstdint>
#include <vector>

#include <torch/torch.h>

#include "pls4d/model/loss_options.hpp"
#include "pls4d/model/network_tensors.hpp"

namespace pls4d::model {

// Ground truth for every point of level 0.
struct LossTargets {
  torch::Tensor labels;      // [N] int64 learning classes 0..C (0 = ignored)
  torch::Tensor objectness;  // [N] float, per-instance min-max normalised Gaussian in [0, 1], 0 on stuff
  torch::Tensor instances;   // [N] int64, 0 = no instance; otherwise unique per (class, id) in the volume
  torch::Tensor coords;      // [N, 4] float x, y, z, t (world, t = scan offset, not normalised)
};

struct Losses {
  torch::Tensor total;
  torch::Tensor cross_entropy;
  torch::Tensor objectness;
  torch::Tensor instance;  // 0 in pre-training or without instances
  torch::Tensor variance;
};

// Cross-entropy over classes 1..C ignoring class 0; with class_weights (C + 1 entries, index =
// class) the weighted mean. Throws std::invalid_argument when the count does not fit the logits.
torch::Tensor semanticLoss(const torch::Tensor& logits, const torch::Tensor& labels,
                           const std::vector<double>& class_weights = {});
// mean(w (c - g)^2), w = positive_weight where g > 0, else 1.
torch::Tensor objectnessLoss(const torch::Tensor& objectness, const torch::Tensor& target, double positive_weight);
// Membership of every point under the Gaussian of a seed (Eq. 1, unnormalised, diagonal
// covariance): exp(-1/2 sum_d (x_d - mu_d)^2 / s2_d) over [embedding, x, y, z, t].
// points [N, D+4], mean [D+4], variance [D+4] -> [N].
torch::Tensor membership(const torch::Tensor& points, const torch::Tensor& mean, const torch::Tensor& variance);
// Per instance: a random seed among its points with objectness target > seed_objectness (the
// instance's best point when none is), then the MSE of its membership against the instance mask,
// balanced between the instance and the rest; summed over instances.
torch::Tensor instanceLoss(const NetworkTensors& out, const LossTargets& targets, double seed_objectness,
                           std::uint64_t seed);
// MSE of each instance point's variance to its instance's mean variance.
torch::Tensor varianceLoss(const torch::Tensor& variance, const torch::Tensor& instances);

// total = CE + w_obj obj + w_inst inst + w_var var; pretrain: CE + w_obj obj only.
Losses computeLosses(const NetworkTensors& out, const LossTargets& targets, const LossOptions& options,
                     bool pretrain, std::uint64_t seed);

}  // namespace pls4d::model
