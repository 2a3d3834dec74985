#pragma once
#include <cstdint>
#include <map>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>

#include "pls4d/tracking/tracker_interface.hpp"
#include "tracker_output.hpp"

namespace pls4d::tracking {

// Cross-volume association of the paper (supplementary "Tracking"). It remembers, per scan still
// inside the window, the track id last given to each (scan, point index); on the points the new
// volume shares with that memory it computes IoU between remembered tracks and the new volume's
// instances, and solves the assignment optimally (Hungarian) under IoU > min_iou and the minimum
// sizes. Unmatched instances start new tracks; a track unmatched for more than max_age steps ends.
// Merge (two tracks onto one instance): the higher-IoU track keeps it, the other goes unmatched.
// Split (one track onto two instances): the higher-IoU part keeps the id, the other part is new.
// A gap in an object's visibility is bridged only while one of its labelled scans is still in
// the volume (no motion model: that is the Kalman baseline's job). With centroid_gate_m > 0 an
// instance that overlap left unmatched (its past points were not sampled into this volume, or
// the clustering cut it differently) takes the nearest unmatched alive track by last centroid.
class VolumeAssociationTracker : public TrackerInterface {
 public:
  VolumeAssociationTracker(const TrackerOptions& options, const LabelConfig& labels);
  TrackResult track(const TrackerInput& input) override;
  std::string saveState() const override;
  void restoreState(const std::string& state) override;

  std::size_t aliveTracks() const { return misses_.size(); }

 private:
  static constexpr std::uint32_t kAbsent = 0xFFFFFFFFu;

  // The centroid fallback (centroid_gate_m > 0): assigns tracks to unmatched instances in place.
  void matchByCentroid(const std::vector<Eigen::Vector3d>& centre, const std::vector<int>& volume_size,
                       std::vector<std::uint32_t>& track_of_local, std::vector<char>& matched_local) const;

  TrackerOptions options_;
  std::vector<std::uint32_t> raw_lut_;
  detail::IdAllocator ids_;
  detail::SequenceGuard guard_;
  // scan -> per source point index: track id last assigned (0 = none), kAbsent = never seen.
  std::map<FrameIndex, std::vector<std::uint32_t>> memory_;
  // alive track id -> steps since its last match
  std::unordered_map<std::uint32_t, int> misses_;
  // alive track id -> centroid of its current-scan points when it was last given (world frame)
  std::unordered_map<std::uint32_t, Eigen::Vector3d> centroid_;
  std::vector<std::int32_t> row_of_id_;  // scratch: track id -> row, -1 between calls
  std::vector<std::uint8_t> alive_;      // scratch: 1 for ids in misses_ during a call, else 0
};

}  // namespace pls4d::tracking
