#include "pls4d/model/augmentation.hpp"

#include <Eigen/Geometry>

namespace pls4d::model {

Eigen::Matrix3f randomTransform(const TrainConfig& c, std::mt19937_64& rng) {
  std::uniform_real_distribution<float> angle(0.0f, 6.2831853f);
  std::uniform_real_distribution<float> scale(static_cast<float>(c.scale_min), static_cast<float>(c.scale_max));
  Eigen::Matrix3f r = Eigen::Matrix3f::Identity();
  if (c.rotate_z) r = Eigen::AngleAxisf(angle(rng), Eigen::Vector3f::UnitZ()).toRotationMatrix();
  Eigen::Vector3f s(scale(rng), scale(rng), scale(rng));
  if (c.flip_x && std::bernoulli_distribution(0.5)(rng)) s.x() = -s.x();
  return s.asDiagonal() * r;
}

std::vector<std::size_t> dropPoints(const std::vector<std::size_t>& keep, double max_fraction, std::size_t min_kept,
                                    std::mt19937_64& rng) {
  if (max_fraction <= 0.0 || keep.size() <= min_kept) return keep;
  const double p = std::uniform_real_distribution<double>(0.0, max_fraction)(rng);
  std::bernoulli_distribution drop(p);
  std::vector<std::size_t> out;
  out.reserve(keep.size());
  for (const auto i : keep)
    if (!drop(rng)) out.push_back(i);
  if (out.size() < min_kept) return keep;
  return out;
}

}  // namespace pls4d::model
