#include "pls4d/model/losses.hpp"

#include <random>
#include <stdexcept>
#include <string>

namespace pls4d::model {

torch::Tensor semanticLoss(const torch::Tensor& logits, const torch::Tensor& labels,
                           const std::vector<double>& class_weights) {
  // Logits index class c at c - 1; class 0 becomes -1 and is ignored.
  const auto target = labels.to(torch::kLong) - 1;
  if ((target >= 0).sum().item<int64_t>() == 0) return logits.sum() * 0.0;
  auto options = torch::nn::functional::CrossEntropyFuncOptions().ignore_index(-1);
  if (!class_weights.empty()) {
    if (static_cast<int64_t>(class_weights.size()) != logits.size(1) + 1)
      throw std::invalid_argument("semanticLoss: " + std::to_string(class_weights.size()) + " class weights for " +
                                  std::to_string(logits.size(1)) + " classes + the ignored one");
    // Weighted mean over the labelled points (torch divides by the sum of their weights).
    options.weight(torch::tensor(std::vector<double>(class_weights.begin() + 1, class_weights.end()),
                                 logits.options().dtype(torch::kDouble))
                       .to(logits.dtype()));
  }
  return torch::nn::functional::cross_entropy(logits, target, options);
}

torch::Tensor objectnessLoss(const torch::Tensor& objectness, const torch::Tensor& target, double positive_weight) {
  const auto w = torch::where(target > 0, torch::full_like(target, positive_weight), torch::ones_like(target));
  return (w * (objectness - target).square()).mean();
}

torch::Tensor membership(const torch::Tensor& points, const torch::Tensor& mean, const torch::Tensor& variance) {
  return torch::exp(-0.5 * ((points - mean.unsqueeze(0)).square() / variance.unsqueeze(0)).sum(1));
}

torch::Tensor instanceLoss(const NetworkTensors& out, const LossTargets& targets, double seed_objectness,
                           std::uint64_t seed) {
  const auto ids = std::get<0>(torch::_unique(targets.instances));
  const auto points = torch::cat({out.embedding, targets.coords.to(out.embedding.dtype())}, 1);
  auto loss = out.embedding.sum() * 0.0;
  std::mt19937_64 rng(seed);
  const auto ids_a = ids.accessor<int64_t, 1>();
  for (int64_t i = 0; i < ids_a.size(0); ++i) {
    if (ids_a[i] <= 0) continue;
    const auto mask = targets.instances == ids_a[i];
    auto candidates = torch::nonzero(mask & (targets.objectness > seed_objectness)).flatten();
    if (candidates.numel() == 0) {
      // No point near the centre (a truncated object): its best point stands in.
      candidates = torch::argmax(torch::where(mask, targets.objectness, torch::full_like(targets.objectness, -1.0)))
                       .reshape({1});
    }
    std::uniform_int_distribution<int64_t> pick(0, candidates.numel() - 1);
    const int64_t s = candidates[pick(rng)].item<int64_t>();
    const auto p = membership(points, points[s], out.variance[s]);
    const auto m = mask.to(p.dtype());
    // Balanced so that a 50-point car in a 50k-point volume still matters.
    const auto err = (p - m).square();
    loss = loss + 0.5 * ((err * m).sum() / m.sum() + (err * (1 - m)).sum() / (1 - m).sum().clamp_min(1.0));
  }
  return loss;
}

torch::Tensor varianceLoss(const torch::Tensor& variance, const torch::Tensor& instances) {
  const auto thing = torch::nonzero(instances > 0).flatten();
  if (thing.numel() == 0) return variance.sum() * 0.0;
  const auto inverse = std::get<1>(torch::_unique(instances.index_select(0, thing), false, true));
  const int64_t n = inverse.max().item<int64_t>() + 1;
  const auto v = variance.index_select(0, thing);
  const auto sums = torch::zeros({n, v.size(1)}, v.options()).index_add(0, inverse, v);
  const auto counts = torch::zeros({n}, v.options()).index_add(0, inverse, torch::ones({v.size(0)}, v.options()));
  const auto means = sums / counts.unsqueeze(1);
  return (v - means.index_select(0, inverse)).square().mean();
}

Losses computeLosses(const NetworkTensors& out, const LossTargets& targets, const LossOptions& options,
                     bool pretrain, std::uint64_t seed) {
  Losses l;
  l.cross_entropy = semanticLoss(out.semantic_logits, targets.labels, options.class_weights);
  l.objectness = objectnessLoss(out.objectness, targets.objectness, options.objectness_positive_weight);
  l.total = l.cross_entropy + options.objectness_weight * l.objectness;
  if (pretrain) {
    l.instance = torch::zeros({});
    l.variance = torch::zeros({});
    return l;
  }
  l.instance = instanceLoss(out, targets, options.seed_objectness, seed);
  l.variance = varianceLoss(out.variance, targets.instances);
  l.total = l.total + options.instance_weight * l.instance + options.variance_weight * l.variance;
  return l;
}

}  // namespace pls4d::model
