#pragma once
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "pls4d/synth/random.hpp"
#include "pls4d/synth/synth_options.hpp"

namespace pls4d::synth {

// Where something stands relative to the main road's centre line: arc length s and lateral
// offset d (positive = left of the driving direction).
struct RoadFrame {
  Eigen::Vector2d position;  // centre-line point at s
  Eigen::Vector2d tangent;   // unit, driving direction
  Eigen::Vector2d normal;    // unit, to the left
  double heading = 0.0;      // rad
  Eigen::Vector2d at(double d) const { return position + d * normal; }
};

// Per stretch and side: what lies beside the road there.
struct StretchLayout {
  bool parking = false;      // the strip between lane and kerb is parking (else road shoulder)
  bool parking_lot = false;  // lot behind the sidewalk
};

// A straight side street branching off the main road at arc length s.
struct SideRoad {
  double s = 0.0;
  int side = 1;  // +1 left, -1 right
  Eigen::Vector2d start, direction;
  double length = 0.0;
};

// The road network and the ground classes: a raster of raw SemanticKITTI ids on the flat
// ground plane z = 0 (road, lane-marking, parking, sidewalk, terrain).
class Road {
 public:
  Road(const RoadOptions& options, double drive_length, Rng& rng);

  double beginS() const { return s_begin_; }
  double endS() const { return s_end_; }
  // Extrapolates straight beyond the ends.
  RoadFrame frameAt(double s) const;

  // Distance from the centre line to the kerb (constant, so sidewalks run straight on).
  double kerbOffset() const { return options_.lane_width + options_.parking_width; }
  const StretchLayout& layout(double s, int side) const;
  const std::vector<SideRoad>& sideRoads() const { return side_roads_; }

  // Raw id of the ground at (x, y); terrain outside the raster.
  std::uint8_t groundClass(double x, double y) const {
    const auto ix = static_cast<long>(std::floor((x - origin_.x()) * inv_cell_));
    const auto iy = static_cast<long>(std::floor((y - origin_.y()) * inv_cell_));
    if (ix < 0 || iy < 0 || ix >= nx_ || iy >= ny_) return kTerrain;
    return raster_[static_cast<std::size_t>(iy * nx_ + ix)];
  }

  static constexpr std::uint8_t kRoad = 40, kParking = 44, kSidewalk = 48, kLaneMarking = 60, kTerrain = 72;

 private:
  int stretchIndex(double s) const;
  void rasterise();
  void paint(double x, double y, std::uint8_t raw, std::vector<float>& best, float priority);

  RoadOptions options_;
  double s_begin_ = 0.0, s_end_ = 0.0, ds_ = 0.5;
  std::vector<Eigen::Vector2d> points_;
  std::vector<double> headings_;
  std::vector<StretchLayout> left_, right_;
  std::vector<SideRoad> side_roads_;
  Eigen::Vector2d origin_;
  double inv_cell_ = 1.0;
  long nx_ = 0, ny_ = 0;
  std::vector<std::uint8_t> raster_;
};

}  // namespace pls4d::synth
