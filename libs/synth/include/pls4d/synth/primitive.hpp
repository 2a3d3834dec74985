#pragma once
#include <cstdint>
#include <limits>

#include <Eigen/Core>

namespace pls4d::synth {

// A solid the LiDAR can hit: an upright shape rotated about z only (everything in a street
// scene stands upright), so a ray enters the local frame with one 2-D rotation.
struct Primitive {
  enum class Shape : std::uint8_t { kBox, kCylinder, kEllipsoid };
  Shape shape = Shape::kBox;
  Eigen::Vector3f center = Eigen::Vector3f::Zero();
  float yaw = 0.0f;
  // Box: half extents. Cylinder: x = radius, z = half height. Ellipsoid: semi-axes.
  Eigen::Vector3f half = Eigen::Vector3f::Ones();
  std::uint32_t label = 0;  // encoded SemanticKITTI label (raw semantic | instance << 16)
  float remission = 0.3f;   // material remission of this object
  std::int32_t object = -1; // index into the scene's objects (things), -1 for stuff

  // Radius of a vertical cylinder around center enclosing the shape (for grid binning).
  float footprintRadius() const;
};

constexpr float kNoHit = std::numeric_limits<float>::infinity();

// Distance along a unit ray o + t d to the first hit in (0, t_max), or kNoHit.
float intersect(const Primitive& p, const Eigen::Vector3f& o, const Eigen::Vector3f& d, float t_max);

// Signed-distance-like measure of how far x lies from the surface (0 on it); for tests.
float surfaceDistance(const Primitive& p, const Eigen::Vector3f& x);

}  // namespace pls4d::synth
