#pragma once
// The class prior put back into the network's semantic decision (logit adjustment). Training
// draws its crops class-balanced and weights the loss against the class shares, so the network
// scores rare classes as if they were as common as road; on a real scene that paints a few
// points of classes that are not there (each such class then enters S_cls and mIoU at IoU 0).
// Adding strength x log(share) to each class's logit undoes that bias by `strength` (0: none,
// 1: the whole prior of the data). The shares are the label configuration's `content` (all of
// SemanticKITTI), not the few training frames.
#include <vector>

#include "pls4d/core/label_config.hpp"

namespace pls4d::pipeline {

// One bias per learning class 1..C-1 (the network's logits), strength x ln(share), centred
// on their mean; empty for strength 0. Throws pls4d::Error (kConfig) naming the label file when
// strength is not 0 and the file has no `content`, or strength is not finite or negative.
std::vector<float> classPriorBias(const LabelConfig& labels, double strength);

}  // namespace pls4d::pipeline
