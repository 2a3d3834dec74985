#pragma once
// Per-class weights of the semantic cross-entropy from the training data's class frequencies
// (issue 13: class-balanced losses). Torch-free: the trainer computes them once from the labels.
#include <cstdint>
#include <string>
#include <vector>

namespace pls4d::model {

enum class ClassWeighting {
  kNone,                  // every class 1
  kInverseSqrtFrequency,  // w_c ~ 1 / sqrt(f_c): rare classes count more, without the noise of 1 / f_c
};

// "none" | "inverse_sqrt_frequency"; throws pls4d::Error (kConfig naming `where`) otherwise.
ClassWeighting parseClassWeighting(const std::string& text, const std::string& where);
const char* toString(ClassWeighting weighting);

// counts[c]: labelled points of learning class c (index 0, the ignored class, is not weighted).
// Returns one weight per entry, weight[0] = 0. With kInverseSqrtFrequency the weights of the
// classes present are scaled so that the mean weight of a labelled point is 1, then capped at
// max_weight; a class absent from the counts gets 1 (its only points may be pasted instances of
// other data, whose frequency the counts do not know). Empty for kNone.
std::vector<double> classWeights(const std::vector<std::uint64_t>& counts, ClassWeighting weighting, double max_weight);

}  // namespace pls4d::model
