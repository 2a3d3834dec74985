#pragma once
// Weights of the training losses (torch-free: part of the training configuration).

namespace pls4d::model {

// Values from config/train.yaml (`losses` section).
struct LossOptions {
  double objectness_weight = 1.0;
  double instance_weight = 0.1;
  double variance_weight = 0.01;
  // w of the objectness MSE where the target is > 0 (1 elsewhere).
  double objectness_positive_weight = 100.0;
  // Seeds of the instance loss are drawn among the instance's points with target above this.
  double seed_objectness = 0.9;
};

}  // namespace pls4d::model
