#include "pls4d/clustering/oracle_outputs.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <unordered_map>

#include <Eigen/Core>

#include "pls4d/core/error.hpp"

namespace pls4d::clustering {

OracleOutputs makeOracleOutputs(const float* xyz, std::size_t n, const std::uint32_t* gt, const OracleOptions& o) {
  if (o.embedding_dim < 3) throw Error(ErrorCode::kInvalidArgument, "OracleOptions.embedding_dim", "must be at least 3");
  if (n > 0 && (xyz == nullptr || gt == nullptr)) throw Error(ErrorCode::kInvalidArgument, "makeOracleOutputs", "null xyz or gt_instance");
  const std::size_t d = o.embedding_dim;
  struct Stats {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    std::size_t count = 0;
    std::vector<float> code;
    float dmin = 1e30f, dmax = -1e30f;
    Eigen::Vector3f centre;
  };
  std::unordered_map<std::uint32_t, Stats> stats;
  for (std::size_t i = 0; i < n; ++i) {
    if (gt[i] == 0) continue;
    auto& s = stats[gt[i]];
    s.sum += Eigen::Vector3f(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]).cast<double>();
    ++s.count;
  }
  std::mt19937 rng(o.seed);
  std::uniform_real_distribution<float> code(-o.code_scale, o.code_scale);
  std::normal_distribution<float> noise(0.0f, o.embedding_noise / std::sqrt(static_cast<float>(d)));
  // Codes drawn in id order so that results do not depend on hash-map iteration order.
  std::vector<std::uint32_t> ids;
  for (auto& kv : stats) ids.push_back(kv.first);
  std::sort(ids.begin(), ids.end());
  for (const auto id : ids) {
    auto& s = stats[id];
    s.centre = (s.sum / static_cast<double>(s.count)).cast<float>();
    s.code.resize(d);
    for (std::size_t k = 3; k < d; ++k) s.code[k] = code(rng);
  }

  OracleOutputs out;
  out.embedding_dim = d;
  out.embedding.resize(n * d);
  out.variance.resize(n * (d + 4));
  out.objectness.assign(n, 0.0f);
  std::vector<float> dist(n, 0.0f);
  for (std::size_t i = 0; i < n; ++i) {
    float* e = &out.embedding[i * d];
    const Eigen::Vector3f p(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
    if (gt[i] == 0) {
      for (std::size_t k = 0; k < d; ++k) e[k] = (k < 3 ? p[static_cast<Eigen::Index>(k)] : code(rng)) + noise(rng);
    } else {
      auto& s = stats[gt[i]];
      for (std::size_t k = 0; k < d; ++k) e[k] = (k < 3 ? s.centre[static_cast<Eigen::Index>(k)] : s.code[k]) + noise(rng);
      dist[i] = std::exp(-(p - s.centre).squaredNorm() / (2.0f * o.objectness_sigma_m * o.objectness_sigma_m));
      s.dmin = std::min(s.dmin, dist[i]);
      s.dmax = std::max(s.dmax, dist[i]);
    }
    float* v = &out.variance[i * (d + 4)];
    std::fill(v, v + d, o.embedding_variance);
    std::fill(v + d, v + d + 3, o.xyz_variance);
    v[d + 3] = o.time_variance;
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (gt[i] == 0) continue;
    const auto& s = stats[gt[i]];
    out.objectness[i] = s.dmax > s.dmin ? (dist[i] - s.dmin) / (s.dmax - s.dmin) : 1.0f;
  }
  return out;
}

ClusterInput oracleInput(const OracleOutputs& outputs, const float* xyz, const float* time, const std::uint8_t* semantic,
                         std::size_t num_points) {
  ClusterInput in;
  in.num_points = num_points;
  in.xyz = xyz;
  in.time = time;
  in.embedding = outputs.embedding.data();
  in.embedding_dim = outputs.embedding_dim;
  in.variance = outputs.variance.data();
  in.objectness = outputs.objectness.data();
  in.semantic = semantic;
  return in;
}

}  // namespace pls4d::clustering
