#include "pls4d/synth/lidar.hpp"

#include <algorithm>
#include <cmath>
#include <thread>

#include "pls4d/synth/random.hpp"

namespace pls4d::synth {
namespace {
constexpr double kDegToRad = 3.141592653589793 / 180.0;
constexpr float kGridCell = 1.0f;  // m; measured: 0.5 and 2 m are slower (bench_synth)
}  // namespace

LidarSimulator::LidarSimulator(const SynthOptions& options) : sensor_(options.sensor) {
  const int nb = sensor_.num_beams, na = sensor_.azimuth_steps;
  for (int b = 0; b < nb; ++b) {
    const double el = nb == 1 ? sensor_.elevation_max_deg
                              : sensor_.elevation_max_deg - (sensor_.elevation_max_deg - sensor_.elevation_min_deg) * b / (nb - 1);
    cos_el_.push_back(static_cast<float>(std::cos(el * kDegToRad)));
    sin_el_.push_back(static_cast<float>(std::sin(el * kDegToRad)));
  }
  for (int a = 0; a < na; ++a) {
    const double az = -3.141592653589793 + 2.0 * 3.141592653589793 * a / na;
    cos_az_.push_back(static_cast<float>(std::cos(az)));
    sin_az_.push_back(static_cast<float>(std::sin(az)));
  }
  ground_remission_.fill(0.3f);
  for (const auto& [raw, value] : options.remission)
    if (raw < 256) ground_remission_[raw] = static_cast<float>(value);
}

Eigen::Vector3f LidarSimulator::direction(int beam, int step) const {
  const auto b = static_cast<std::size_t>(beam), a = static_cast<std::size_t>(step);
  return {cos_el_[b] * cos_az_[a], cos_el_[b] * sin_az_[a], sin_el_[b]};
}

Scan LidarSimulator::scan(const Scene& scene, double t, std::uint64_t noise_key, int num_threads) {
  const Pose pose = scene.sensorPose(t);
  scene.primitivesAt(t, primitives_);
  max_top_ = 0.0f;
  for (const auto& p : primitives_) max_top_ = std::max(max_top_, p.center.z() + p.half.z());
  const Eigen::Vector2f c = pose.translation().head<2>().cast<float>();
  grid_.build(primitives_, c, static_cast<float>(sensor_.max_range) + 1.0f, kGridCell);

  const int nb = sensor_.num_beams;
  std::vector<Scan> beams(static_cast<std::size_t>(nb));
  const int threads = std::max(1, std::min(num_threads, nb));
  // Beams are dealt round-robin: low beams end on the ground early, high ones travel far.
  auto work = [&](int first) {
    for (int b = first; b < nb; b += threads) castBeam(scene, b, pose, noise_key, beams[static_cast<std::size_t>(b)]);
  };
  std::vector<std::thread> pool;
  for (int j = 1; j < threads; ++j) pool.emplace_back(work, j);
  work(0);
  for (auto& th : pool) th.join();

  Scan out;
  std::size_t total = 0;
  for (const auto& s : beams) total += s.labels.size();
  std::vector<float> xyzr;
  xyzr.reserve(total * 4);
  out.labels.reserve(total);
  out.primitives.reserve(total);
  out.rays.reserve(total);
  for (const auto& s : beams) {
    xyzr.insert(xyzr.end(), s.cloud.raw().begin(), s.cloud.raw().end());
    out.labels.insert(out.labels.end(), s.labels.begin(), s.labels.end());
    out.primitives.insert(out.primitives.end(), s.primitives.begin(), s.primitives.end());
    out.rays.insert(out.rays.end(), s.rays.begin(), s.rays.end());
  }
  out.cloud = PointCloud(std::move(xyzr));
  return out;
}

void LidarSimulator::castBeam(const Scene& scene, int beam, const Pose& pose, std::uint64_t noise_key,
                              Scan& out) const {
  const int na = sensor_.azimuth_steps;
  const Eigen::Matrix3f rot = pose.linear().cast<float>();
  const Eigen::Vector3f o = pose.translation().cast<float>();
  const auto max_range = static_cast<float>(sensor_.max_range);
  const auto min_range = static_cast<float>(sensor_.min_range);
  const auto sigma = static_cast<float>(sensor_.range_noise_sigma);
  const auto rem_sigma = static_cast<float>(sensor_.remission_noise_sigma);
  out.cloud.reserve(static_cast<std::size_t>(na));
  const Road& road = *scene.road;
  for (int a = 0; a < na; ++a) {
    const auto ray = static_cast<std::uint32_t>(beam * na + a);
    const std::uint64_t key = hash64(noise_key ^ (static_cast<std::uint64_t>(ray) * 0x9E3779B97F4A7C15ull));
    if (hashUniform(key) < sensor_.dropout_probability) continue;
    const Eigen::Vector3f ds = direction(beam, a);
    const Eigen::Vector3f d = rot * ds;
    float t_limit = max_range;
    if (d.z() < 0) t_limit = std::min(t_limit, -o.z() / d.z());  // the ground plane z = 0
    if (d.z() > 0) t_limit = std::min(t_limit, (max_top_ - o.z()) / d.z() + 1e-3f);
    float t = kNoHit;
    const int hit = grid_.cast(o, d, t_limit, t);
    std::uint32_t label;
    float rem;
    if (hit >= 0) {
      const Primitive& p = primitives_[static_cast<std::size_t>(hit)];
      label = p.label;
      rem = p.remission;
    } else if (d.z() < 0 && -o.z() / d.z() <= max_range) {
      t = -o.z() / d.z();
      const Eigen::Vector3f g = o + t * d;
      label = road.groundClass(g.x(), g.y());
      rem = ground_remission_[label];
    } else {
      continue;  // sky or beyond range: no return
    }
    const float r = t + sigma * static_cast<float>(hashNormal(key + 1));
    if (r < min_range || r > max_range) continue;
    rem = std::clamp(rem + rem_sigma * static_cast<float>(hashNormal(key + 2)), 0.0f, 1.0f);
    out.cloud.push_back(ds.x() * r, ds.y() * r, ds.z() * r, rem);
    out.labels.push_back(label);
    out.primitives.push_back(hit);
    out.rays.push_back(ray);
  }
}

}  // namespace pls4d::synth
