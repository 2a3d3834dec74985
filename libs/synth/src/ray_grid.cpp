#include "pls4d/synth/ray_grid.hpp"

#include <algorithm>
#include <cmath>

namespace pls4d::synth {

void RayGrid::build(const std::vector<Primitive>& primitives, const Eigen::Vector2f& center, float half_extent,
                    float cell) {
  primitives_ = &primitives;
  cell_ = cell;
  inv_cell_ = 1.0f / cell;
  n_ = std::max(1, static_cast<int>(std::ceil(2.0f * half_extent * inv_cell_)));
  origin_ = center - Eigen::Vector2f(half_extent, half_extent);
  const auto cells = static_cast<std::size_t>(n_) * static_cast<std::size_t>(n_);
  cell_start_.assign(cells + 1, 0);
  cell_top_.assign(cells, -1e30f);

  // Two passes (count, fill) give a compact CSR layout without per-cell vectors.
  auto range = [&](const Primitive& p, int& x0, int& x1, int& y0, int& y1) {
    const float r = p.footprintRadius();
    x0 = static_cast<int>(std::floor((p.center.x() - r - origin_.x()) * inv_cell_));
    x1 = static_cast<int>(std::floor((p.center.x() + r - origin_.x()) * inv_cell_));
    y0 = static_cast<int>(std::floor((p.center.y() - r - origin_.y()) * inv_cell_));
    y1 = static_cast<int>(std::floor((p.center.y() + r - origin_.y()) * inv_cell_));
    if (x1 < 0 || y1 < 0 || x0 >= n_ || y0 >= n_) return false;
    x0 = std::max(x0, 0);
    y0 = std::max(y0, 0);
    x1 = std::min(x1, n_ - 1);
    y1 = std::min(y1, n_ - 1);
    return true;
  };
  for (const auto& p : primitives) {
    int x0, x1, y0, y1;
    if (!range(p, x0, x1, y0, y1)) continue;
    const float top = p.center.z() + p.half.z();
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const auto k = static_cast<std::size_t>(y * n_ + x);
        ++cell_start_[k + 1];
        cell_top_[k] = std::max(cell_top_[k], top);
      }
  }
  for (std::size_t k = 0; k < cells; ++k) cell_start_[k + 1] += cell_start_[k];
  items_.resize(cell_start_[cells]);
  std::vector<std::uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t i = 0; i < primitives.size(); ++i) {
    int x0, x1, y0, y1;
    if (!range(primitives[i], x0, x1, y0, y1)) continue;
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) items_[fill[static_cast<std::size_t>(y * n_ + x)]++] = static_cast<std::uint32_t>(i);
  }
}

int RayGrid::cast(const Eigen::Vector3f& o, const Eigen::Vector3f& d, float t_max, float& t_hit) const {
  const auto& prims = *primitives_;
  int ix = static_cast<int>(std::floor((o.x() - origin_.x()) * inv_cell_));
  int iy = static_cast<int>(std::floor((o.y() - origin_.y()) * inv_cell_));
  const int step_x = d.x() >= 0 ? 1 : -1, step_y = d.y() >= 0 ? 1 : -1;
  const float inf = kNoHit;
  const float dt_x = d.x() != 0 ? cell_ / std::abs(d.x()) : inf;
  const float dt_y = d.y() != 0 ? cell_ / std::abs(d.y()) : inf;
  float t_next_x = d.x() != 0 ? ((static_cast<float>(ix + (step_x > 0)) * cell_ + origin_.x()) - o.x()) / d.x() : inf;
  float t_next_y = d.y() != 0 ? ((static_cast<float>(iy + (step_y > 0)) * cell_ + origin_.y()) - o.y()) / d.y() : inf;
  float t_enter = 0.0f, best = t_max;
  int hit = -1;
  while (ix >= 0 && iy >= 0 && ix < n_ && iy < n_) {
    const float t_exit = std::min(t_next_x, t_next_y);
    const auto k = static_cast<std::size_t>(iy * n_ + ix);
    // Lowest z of the ray inside this cell; nothing to hit if it passes above every top.
    const float z_low = o.z() + d.z() * (d.z() < 0 ? std::min(t_exit, best) : t_enter);
    if (z_low <= cell_top_[k]) {
      for (std::uint32_t j = cell_start_[k]; j < cell_start_[k + 1]; ++j) {
        const float t = intersect(prims[items_[j]], o, d, best);
        if (t < best) {
          best = t;
          hit = static_cast<int>(items_[j]);
        }
      }
    }
    if (best <= t_exit || t_exit >= t_max) break;
    t_enter = t_exit;
    if (t_next_x < t_next_y) {
      ix += step_x;
      t_next_x += dt_x;
    } else {
      iy += step_y;
      t_next_y += dt_y;
    }
  }
  t_hit = hit >= 0 ? best : inf;
  return hit;
}

int castBruteForce(const std::vector<Primitive>& primitives, const Eigen::Vector3f& o, const Eigen::Vector3f& d,
                   float t_max, float& t_hit) {
  float best = t_max;
  int hit = -1;
  for (std::size_t i = 0; i < primitives.size(); ++i) {
    const float t = intersect(primitives[i], o, d, best);
    if (t < best) {
      best = t;
      hit = static_cast<int>(i);
    }
  }
  t_hit = hit >= 0 ? best : kNoHit;
  return hit;
}

}  // namespace pls4d::synth
