#include "kalman_tracker.hpp"
#include "pls4d/tracking/tracker_interface.hpp"
#include "volume_association_tracker.hpp"

namespace pls4d::tracking {

std::unique_ptr<TrackerInterface> CreateTracker(const TrackerOptions& options, const LabelConfig& labels) {
  if (options.tracker == TrackerKind::kKalman) return std::make_unique<KalmanTracker>(options, labels);
  return std::make_unique<VolumeAssociationTracker>(options, labels);
}

}  // namespace pls4d::tracking
