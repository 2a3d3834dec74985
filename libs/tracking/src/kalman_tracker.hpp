#pragma once
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "pls4d/tracking/tracker_interface.hpp"
#include "tracker_output.hpp"

namespace pls4d::tracking {

// Tracking-by-detection baseline (paper Table 4, "MOT" after AB3DMOT): each local instance's
// current-scan points form a detection (centroid, axis-aligned extent); a constant-velocity
// Kalman filter per track over [position, velocity, extent]; Hungarian on the distance between
// predicted and detected centroids within a gate; a track is born after min_hits updates (only
// then does it get an id) and dies after max_age steps without a match.
class KalmanTracker : public TrackerInterface {
 public:
  KalmanTracker(const TrackerOptions& options, const LabelConfig& labels);
  TrackResult track(const TrackerInput& input) override;
  std::string saveState() const override;
  void restoreState(const std::string& state) override;

 private:
  using State = Eigen::Matrix<double, 9, 1>;  // x y z vx vy vz (m/frame) ex ey ez
  using Cov = Eigen::Matrix<double, 9, 9>;
  struct Track {
    State x;
    Cov p;
    int hits = 0;
    int misses = 0;
    std::uint32_t id = 0;  // 0 until confirmed
  };
  struct Detection {
    std::uint32_t local = 0;
    Eigen::Vector3d centroid, extent;
  };

  void predict(Track& t, double dt) const;
  void update(Track& t, const Detection& d) const;
  std::vector<Detection> detections(const TrackerInput& in) const;

  TrackerOptions options_;
  std::vector<std::uint32_t> raw_lut_;
  detail::IdAllocator ids_;
  detail::SequenceGuard guard_;
  std::vector<Track> tracks_;
  FrameIndex last_frame_ = 0;
};

}  // namespace pls4d::tracking
