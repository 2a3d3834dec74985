#include "pls4d/synth/road.hpp"

#include <algorithm>
#include <cmath>

namespace pls4d::synth {
namespace {
constexpr double kTwoPi = 6.283185307179586;
constexpr double kMarkWidth = 0.15;  // painted lines
}  // namespace

Road::Road(const RoadOptions& options, double drive_length, Rng& rng) : options_(options) {
  s_begin_ = -options.margin;
  s_end_ = drive_length + options.margin;
  // Curvature: two random sinusoids (a smooth, clothoid-like succession of bends).
  const double phase1 = rng.uniform(0, kTwoPi), phase2 = rng.uniform(0, kTwoPi);
  const double lambda = options.curvature_wavelength;
  const auto n = static_cast<std::size_t>(std::ceil((s_end_ - s_begin_) / ds_)) + 1;
  points_.resize(n);
  headings_.resize(n);
  Eigen::Vector2d p(0, 0);
  double heading = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double s = s_begin_ + static_cast<double>(i) * ds_;
    points_[i] = p;
    headings_[i] = heading;
    const double kappa = options.max_curvature *
                         (0.6 * std::sin(kTwoPi * s / lambda + phase1) + 0.4 * std::sin(kTwoPi * s / (0.57 * lambda) + phase2));
    p += ds_ * Eigen::Vector2d(std::cos(heading + 0.5 * kappa * ds_), std::sin(heading + 0.5 * kappa * ds_));
    heading += kappa * ds_;
  }
  const auto stretches = static_cast<std::size_t>((s_end_ - s_begin_) / options.stretch_length) + 1;
  for (auto* side : {&left_, &right_}) {
    side->resize(stretches);
    for (auto& l : *side) {
      l.parking = rng.bernoulli(options.parking_probability);
      l.parking_lot = rng.bernoulli(options.parking_lot_probability);
    }
  }
  for (double s = s_begin_ + options.side_road_spacing * rng.uniform(0.3, 1.0); s < s_end_ - 10.0;
       s += options.side_road_spacing * rng.uniform(0.6, 1.4)) {
    const double u = rng.uniform();
    for (int side : {1, -1}) {
      if ((side == 1 && u > 0.66) || (side == -1 && u < 0.33)) continue;  // left, right or a crossing
      const RoadFrame f = frameAt(s);
      side_roads_.push_back({s, side, f.position, side * f.normal, options.side_road_length});
    }
  }
  rasterise();
}

RoadFrame Road::frameAt(double s) const {
  const double x = (s - s_begin_) / ds_;
  const auto last = static_cast<double>(points_.size() - 1);
  const double xi = std::clamp(std::floor(x), 0.0, last - 1.0);
  const auto i = static_cast<std::size_t>(xi);
  RoadFrame f;
  if (x < 0.0 || x > last) {  // straight extrapolation
    const std::size_t k = x < 0.0 ? 0 : points_.size() - 1;
    f.heading = headings_[k];
    f.tangent = {std::cos(f.heading), std::sin(f.heading)};
    f.position = points_[k] + (s - (s_begin_ + static_cast<double>(k) * ds_)) * f.tangent;
  } else {
    const double w = x - xi;
    f.heading = (1 - w) * headings_[i] + w * headings_[i + 1];
    f.position = (1 - w) * points_[i] + w * points_[i + 1];
    f.tangent = {std::cos(f.heading), std::sin(f.heading)};
  }
  f.normal = {-f.tangent.y(), f.tangent.x()};
  return f;
}

int Road::stretchIndex(double s) const {
  const auto k = static_cast<long>(std::floor((s - s_begin_) / options_.stretch_length));
  return static_cast<int>(std::clamp<long>(k, 0, static_cast<long>(left_.size()) - 1));
}

const StretchLayout& Road::layout(double s, int side) const {
  return (side > 0 ? left_ : right_)[static_cast<std::size_t>(stretchIndex(s))];
}

void Road::paint(double x, double y, std::uint8_t raw, std::vector<float>& best, float priority) {
  const auto ix = static_cast<long>(std::floor((x - origin_.x()) * inv_cell_));
  const auto iy = static_cast<long>(std::floor((y - origin_.y()) * inv_cell_));
  if (ix < 0 || iy < 0 || ix >= nx_ || iy >= ny_) return;
  const auto k = static_cast<std::size_t>(iy * nx_ + ix);
  if (priority < best[k]) {
    best[k] = priority;
    raster_[k] = raw;
  }
}

// Paints the ground classes by sweeping the cross-section along the centre line (cheaper than
// a nearest-centre-line query per cell); where sweeps overlap on the inside of bends the
// nearer centre line wins.
void Road::rasterise() {
  const auto& o = options_;
  const double reach = o.lane_width + o.parking_width + o.sidewalk_width + o.parking_lot_depth;
  Eigen::Vector2d lo = points_.front(), hi = points_.front();
  for (const auto& p : points_) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double pad = reach + o.side_road_length + 5.0;
  origin_ = lo - Eigen::Vector2d(pad, pad);
  inv_cell_ = 1.0 / o.ground_cell;
  nx_ = static_cast<long>(std::ceil((hi.x() - lo.x() + 2 * pad) * inv_cell_));
  ny_ = static_cast<long>(std::ceil((hi.y() - lo.y() + 2 * pad) * inv_cell_));
  raster_.assign(static_cast<std::size_t>(nx_ * ny_), kTerrain);
  std::vector<float> best(raster_.size(), 1e9f);

  const double step = 0.4 * o.ground_cell;
  for (double s = s_begin_; s <= s_end_; s += step) {
    const RoadFrame f = frameAt(s);
    for (double d = -reach; d <= reach; d += step) {
      const int side = d >= 0 ? 1 : -1;
      const double a = std::abs(d);
      const StretchLayout& l = layout(s, side);
      const double kerb = kerbOffset();
      std::uint8_t raw;
      if (a < o.lane_width) {
        const bool centre = a < 0.5 * kMarkWidth && std::fmod(s - s_begin_, 6.0) < 3.0;
        const bool edge = a > o.lane_width - 0.2 - kMarkWidth && a < o.lane_width - 0.2;
        raw = centre || edge ? kLaneMarking : kRoad;
      } else if (a < kerb) {
        raw = l.parking ? kParking : kRoad;
      } else if (a < kerb + o.sidewalk_width) {
        raw = kSidewalk;
      } else if (l.parking_lot && a < kerb + o.sidewalk_width + o.parking_lot_depth) {
        raw = kParking;
      } else {
        continue;
      }
      const Eigen::Vector2d p = f.at(d);
      paint(p.x(), p.y(), raw, best, static_cast<float>(a));
    }
  }
  // Side streets: their road beats everything but the main carriageway, their sidewalk only terrain.
  for (const auto& r : side_roads_) {
    const Eigen::Vector2d n(-r.direction.y(), r.direction.x());
    for (double u = o.lane_width; u <= r.length; u += step) {
      for (double v = -(o.lane_width + o.sidewalk_width); v <= o.lane_width + o.sidewalk_width; v += step) {
        const Eigen::Vector2d p = r.start + u * r.direction + v * n;
        const auto ix = static_cast<long>(std::floor((p.x() - origin_.x()) * inv_cell_));
        const auto iy = static_cast<long>(std::floor((p.y() - origin_.y()) * inv_cell_));
        if (ix < 0 || iy < 0 || ix >= nx_ || iy >= ny_) continue;
        auto& cell = raster_[static_cast<std::size_t>(iy * nx_ + ix)];
        if (cell == kRoad || cell == kLaneMarking) continue;
        if (std::abs(v) < o.lane_width) cell = kRoad;
        else if (cell == kTerrain) cell = kSidewalk;
      }
    }
  }
}

}  // namespace pls4d::synth
