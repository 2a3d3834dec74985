#include "pls4d/model/kernel_points.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "pls4d/core/error.hpp"

namespace pls4d::model {
namespace {

// Uniform double in [0, 1) from the raw engine output, so the result does not depend on the
// standard library's distribution implementation.
double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

// Uniformly random rotation (Shoemake, "Uniform random rotations", Graphics Gems III).
Eigen::Quaterniond randomRotation(std::mt19937_64& rng) {
  const double u1 = uniform01(rng);
  const double u2 = 2.0 * M_PI * uniform01(rng);
  const double u3 = 2.0 * M_PI * uniform01(rng);
  const double a = std::sqrt(1.0 - u1);
  const double b = std::sqrt(u1);
  return Eigen::Quaterniond(a * std::sin(u2), a * std::cos(u2), b * std::sin(u3), b * std::cos(u3)).normalized();
}

}  // namespace

std::vector<Eigen::Vector3f> rigidKernelPoints(int count, float radius, uint64_t seed) {
  if (count < 1) {
    throw Error(ErrorCode::kInvalidArgument, "rigidKernelPoints: count", "must be >= 1, got " + std::to_string(count));
  }
  if (!(radius > 0.0f) || !std::isfinite(radius)) {
    throw Error(ErrorCode::kInvalidArgument, "rigidKernelPoints: radius",
                "must be positive and finite, got " + std::to_string(radius));
  }
  // The reference optimises the kernel by repulsion; a Fibonacci sphere gives an equally even,
  // closed-form spread, and the seeded rotation keeps kernels of different layers unaligned.
  std::mt19937_64 rng(seed);
  const Eigen::Matrix3d rotation = randomRotation(rng).toRotationMatrix();
  std::vector<Eigen::Vector3f> points;
  points.reserve(static_cast<std::size_t>(count));
  points.emplace_back(Eigen::Vector3f::Zero());
  const int on_sphere = count - 1;
  const double golden_angle = M_PI * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < on_sphere; ++i) {
    const double z = 1.0 - (2.0 * i + 1.0) / on_sphere;
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    const double phi = golden_angle * i;
    const Eigen::Vector3d unit(r * std::cos(phi), r * std::sin(phi), z);
    points.emplace_back((rotation * unit).normalized().cast<float>() * radius);
  }
  return points;
}

}  // namespace pls4d::model
