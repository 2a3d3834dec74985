#pragma once
// Random augmentation of one training crop (torch-free): the reference code's rotation about z,
// anisotropic scale and x flip, and point dropout.
#include <cstddef>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "pls4d/model/train_config.hpp"

namespace pls4d::model {

// scale * rotation about z, with the x axis flipped half the time when config.flip_x.
Eigen::Matrix3f randomTransform(const TrainConfig& config, std::mt19937_64& rng);

// Drops each of `keep` with one probability drawn uniformly in [0, max_fraction] per crop, so
// the network sees sparser and denser versions of a scene (far objects, other sensors). Keeps the
// order and at least `min_kept` points (all of them when there are fewer).
std::vector<std::size_t> dropPoints(const std::vector<std::size_t>& keep, double max_fraction, std::size_t min_kept,
                                    std::mt19937_64& rng);

}  // namespace pls4d::model
