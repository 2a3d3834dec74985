#pragma once
#include <string>

namespace pls4d::interop {

// The public output topics' options (config/public_output.yaml); the topic names and QoS are in
// config/qos.yaml (topics labelled_points and instances).
struct PublicOutputOptions {
  bool enabled = true;            // the chain expects the public_output service as a reader
  std::string frame_id = "velodyne";  // std_msgs/Header.frame_id of both topics
  int join_buffer_frames = 32;    // aligned scans held while their labels are on the way
  int velocity_max_gap_frames = 2;  // a track unseen for longer restarts its velocity
  double scan_period_s = 0.1037;    // time between scans for velocities (KITTI's times.txt mean)
};

// Section `public_output`. Error(kIo) for a missing file, Error(kConfig) naming
// "<file>: public_output.<field>" for missing, unknown or out-of-range values.
PublicOutputOptions loadPublicOutputOptions(const std::string& path);

}  // namespace pls4d::interop
