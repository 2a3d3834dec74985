#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "pls4d/core/point_cloud.hpp"
#include "pls4d/core/pose.hpp"
#include "pls4d/synth/ray_grid.hpp"
#include "pls4d/synth/scene.hpp"
#include "pls4d/synth/synth_options.hpp"

namespace pls4d::synth {

// One simulated sweep, points in the sensor frame, in beam-major order (top beam first,
// azimuth increasing from -pi).
struct Scan {
  PointCloud cloud;
  std::vector<std::uint32_t> labels;
  std::vector<std::int32_t> primitives;  // index into Scene::primitivesAt(t) of each point; -1 = ground
  std::vector<std::uint32_t> rays;       // beam * azimuth_steps + step of each point
};

// Casts every beam x azimuth ray of a spinning LiDAR against a scene at one instant (the sweep
// is not rolling-shutter: KITTI scans are motion-compensated to one time).
class LidarSimulator {
 public:
  LidarSimulator(const SynthOptions& options);

  // `noise_key` seeds the per-ray noise (dropouts, range, remission); results do not depend on
  // num_threads. Not thread-safe (reuses buffers); use one simulator per thread.
  Scan scan(const Scene& scene, double t, std::uint64_t noise_key, int num_threads);

  // Unit direction of a ray in the sensor frame.
  Eigen::Vector3f direction(int beam, int step) const;
  const std::vector<Primitive>& lastPrimitives() const { return primitives_; }

 private:
  void castBeam(const Scene& scene, int beam, const Pose& pose, std::uint64_t noise_key, Scan& out) const;

  SensorOptions sensor_;
  std::vector<float> cos_el_, sin_el_, cos_az_, sin_az_;
  std::array<float, 256> ground_remission_{};
  std::vector<Primitive> primitives_;
  RayGrid grid_;
  float max_top_ = 0.0f;
};

}  // namespace pls4d::synth
