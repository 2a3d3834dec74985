#pragma once
// Weights of the training losses (torch-free: part of the training configuration).
#include <vector>

#include "pls4d/model/class_weights.hpp"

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
  // Cross-entropy weight per class from the training data's class frequencies (class_weights.hpp).
  ClassWeighting class_weighting = ClassWeighting::kNone;
  double max_class_weight = 10.0;
  // Filled by the trainer from class_weighting (index = learning class, 0 unused); empty = all 1.
  std::vector<double> class_weights;
};

}  // namespace pls4d::model
