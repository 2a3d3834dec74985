#pragma once
#include <string>

namespace pls4d::tracking {

enum class TrackerKind {
  kAssociation,  // 4D volumes: IoU of instances on the scans two volumes share (paper Sec. 3.1)
  kKalman,       // single-scan instances + constant-velocity Kalman filter (Table 4 baseline)
};

// Cross-volume association (supplementary "Tracking"; the values of the 4D-PLS reference code).
struct AssociationOptions {
  double min_iou = 0.5;             // a match needs IoU > this
  int min_previous_points = 25;     // previous instance needs more points than this on shared points
  int min_current_points = 50;      // current instance likewise
  int max_age = 5;                  // a track unmatched for more steps than this ends
  // > 0: an instance that overlap left unmatched takes the nearest unmatched alive track whose
  // last centroid (current-scan points, world frame) is within this many metres; 0: overlap
  // alone, as the paper and the reference.
  double centroid_gate_m = 0.0;
};

// Tracking-by-detection baseline in the style of AB3DMOT (Weng et al.), on instance centroids.
struct KalmanOptions {
  double gate_m = 2.0;              // max distance predicted centroid -> detection for a match
  int min_hits = 2;                 // updates before a track is confirmed and gets an id (birth)
  int max_age = 5;                  // steps without a match before a track ends (death)
  int min_detection_points = 25;    // current-scan points an instance needs to be a detection
  double process_noise_position = 0.1;    // m^2 per step
  double process_noise_velocity = 0.1;    // (m/step)^2 per step
  double process_noise_extent = 0.01;     // m^2 per step
  double measurement_noise_position = 0.1;  // m^2
  double measurement_noise_extent = 0.1;    // m^2
  double initial_velocity_variance = 10.0;  // (m/step)^2 at birth
};

// Values live in config/tracking.yaml.
struct TrackerOptions {
  TrackerKind tracker = TrackerKind::kAssociation;
  // Output: an instance with fewer points than this in a scan is written as instance 0 there.
  int min_output_points = 25;
  // First track id handed out (ids wrap at 65535 back to it). Above 20 by default: the
  // reference MOTSA/PTQ evaluator (MOPTEval) counts only predicted ids past 4D-PLS's offset of 20.
  int first_track_id = 21;
  AssociationOptions association;
  KalmanOptions kalman;
};

// Throws pls4d::Error(kConfig) naming the field when a value is out of range.
void validate(const TrackerOptions& options, const std::string& where);

// Reads the `tracking:` section; every field required, unknown keys rejected.
// Throws pls4d::Error (kIo, kConfig) naming file and key.
TrackerOptions loadTrackerOptions(const std::string& path);
TrackerOptions parseTrackerOptions(const std::string& yaml_text, const std::string& source);
TrackerOptions loadDefaultTrackerOptions();  // config/tracking.yaml

const char* toString(TrackerKind kind);

}  // namespace pls4d::tracking
