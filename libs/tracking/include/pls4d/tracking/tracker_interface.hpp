#pragma once
#include <memory>
#include <string>

#include "pls4d/core/label_config.hpp"
#include "pls4d/tracking/tracker_input.hpp"
#include "pls4d/tracking/tracking_options.hpp"

namespace pls4d::tracking {

// Gives the instances of successive volumes of a sequence persistent ids. Ids are unique within
// a tracker's lifetime (a new sequence resets the tracks, not the id counter) and fit in the 16
// instance bits of a SemanticKITTI label.
class TrackerInterface {
 public:
  virtual ~TrackerInterface() = default;
  // Volumes of one sequence must come with increasing current_frame; a different sequence name
  // resets the state. Throws pls4d::Error(kInvalidArgument) naming the field on bad input.
  virtual TrackResult track(const TrackerInput& input) = 0;
  // Everything track() has learnt (open tracks, the next id, the sequence), as bytes, and back:
  // a tracker restored from saveState() continues exactly as the one that saved it. Throws
  // pls4d::Error (kFormat, "tracker state") for bytes of another tracker kind or a broken state.
  virtual std::string saveState() const = 0;
  virtual void restoreState(const std::string& state) = 0;
};

// The tracker `options.tracker` names; `labels` maps learning classes back to raw ids for the
// output. Throws pls4d::Error(kConfig) for invalid options.
std::unique_ptr<TrackerInterface> CreateTracker(const TrackerOptions& options, const LabelConfig& labels);

}  // namespace pls4d::tracking
