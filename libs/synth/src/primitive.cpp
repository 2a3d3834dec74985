#include "pls4d/synth/primitive.hpp"

#include <algorithm>
#include <cmath>

namespace pls4d::synth {
namespace {

// Ray into the primitive's frame: translate, then rotate by -yaw about z.
inline void toLocal(const Primitive& p, const Eigen::Vector3f& o, const Eigen::Vector3f& d, Eigen::Vector3f& lo,
                    Eigen::Vector3f& ld) {
  const float c = std::cos(p.yaw), s = std::sin(p.yaw);
  const Eigen::Vector3f r = o - p.center;
  lo = {c * r.x() + s * r.y(), -s * r.x() + c * r.y(), r.z()};
  ld = {c * d.x() + s * d.y(), -s * d.x() + c * d.y(), d.z()};
}

// Smallest root of a t^2 + 2 b t + c = 0 that is > eps, or kNoHit.
inline float firstRoot(float a, float b, float c) {
  const float disc = b * b - a * c;
  if (disc < 0.0f || a <= 0.0f) return kNoHit;
  const float sq = std::sqrt(disc);
  const float t0 = (-b - sq) / a;
  if (t0 > 1e-4f) return t0;
  const float t1 = (-b + sq) / a;
  return t1 > 1e-4f ? t1 : kNoHit;
}

}  // namespace

float Primitive::footprintRadius() const {
  switch (shape) {
    case Shape::kBox: return std::sqrt(half.x() * half.x() + half.y() * half.y());
    case Shape::kCylinder: return half.x();
    case Shape::kEllipsoid: return std::max(half.x(), half.y());
  }
  return 0.0f;
}

float intersect(const Primitive& p, const Eigen::Vector3f& o, const Eigen::Vector3f& d, float t_max) {
  Eigen::Vector3f lo, ld;
  toLocal(p, o, d, lo, ld);
  float t = kNoHit;
  switch (p.shape) {
    case Primitive::Shape::kBox: {
      // Slab test; the ray starts outside every solid (the sensor is in free space).
      float t_near = -kNoHit, t_far = kNoHit;
      for (int k = 0; k < 3; ++k) {
        const float inv = 1.0f / ld[k];  // +-inf for axis-parallel rays is what the test needs
        float a = (-p.half[k] - lo[k]) * inv, b = (p.half[k] - lo[k]) * inv;
        if (a > b) std::swap(a, b);
        if (std::isnan(a)) {  // ray parallel and on a slab plane: inside iff |lo| <= half
          if (std::abs(lo[k]) > p.half[k]) return kNoHit;
          continue;
        }
        t_near = std::max(t_near, a);
        t_far = std::min(t_far, b);
      }
      if (t_near <= t_far && t_near > 1e-4f) t = t_near;
      break;
    }
    case Primitive::Shape::kCylinder: {
      const float r = p.half.x(), hz = p.half.z();
      // Side: |lo.xy + t ld.xy| = r with |z| <= hz.
      const float ts = firstRoot(ld.x() * ld.x() + ld.y() * ld.y(), lo.x() * ld.x() + lo.y() * ld.y(),
                                 lo.x() * lo.x() + lo.y() * lo.y() - r * r);
      if (ts != kNoHit && std::abs(lo.z() + ts * ld.z()) <= hz) t = ts;
      // Caps.
      if (ld.z() != 0.0f) {
        for (float zc : {hz, -hz}) {
          const float tc = (zc - lo.z()) / ld.z();
          if (tc > 1e-4f && tc < t) {
            const float x = lo.x() + tc * ld.x(), y = lo.y() + tc * ld.y();
            if (x * x + y * y <= r * r) t = tc;
          }
        }
      }
      break;
    }
    case Primitive::Shape::kEllipsoid: {
      const Eigen::Vector3f so = lo.cwiseQuotient(p.half), sd = ld.cwiseQuotient(p.half);
      t = firstRoot(sd.squaredNorm(), so.dot(sd), so.squaredNorm() - 1.0f);
      break;
    }
  }
  return t < t_max ? t : kNoHit;
}

float surfaceDistance(const Primitive& p, const Eigen::Vector3f& x) {
  const float c = std::cos(p.yaw), s = std::sin(p.yaw);
  const Eigen::Vector3f r = x - p.center;
  const Eigen::Vector3f q(c * r.x() + s * r.y(), -s * r.x() + c * r.y(), r.z());
  auto box2 = [](const Eigen::VectorXf& a) {
    const Eigen::VectorXf outside = a.cwiseMax(0.0f);
    return outside.norm() + std::min(a.maxCoeff(), 0.0f);
  };
  switch (p.shape) {
    case Primitive::Shape::kBox: return box2((q.cwiseAbs() - p.half).eval());
    case Primitive::Shape::kCylinder: {
      Eigen::VectorXf a(2);
      a << std::hypot(q.x(), q.y()) - p.half.x(), std::abs(q.z()) - p.half.z();
      return box2(a);
    }
    case Primitive::Shape::kEllipsoid: return (q.cwiseQuotient(p.half).norm() - 1.0f) * p.half.minCoeff();
  }
  return 0.0f;
}

}  // namespace pls4d::synth
