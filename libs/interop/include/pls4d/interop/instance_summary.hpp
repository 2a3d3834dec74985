#pragma once
// Per-instance figures of one labelled scan (pls4d_msgs/Instance), and their velocities from
// one scan to the next.
#include <cstdint>
#include <map>
#include <vector>

#include "pls4d/core/ids.hpp"
#include "pls4d/core/point_cloud.hpp"
#include "pls4d/core/pose.hpp"
#include "pls4d/interop/point_cloud2.hpp"

namespace pls4d::interop {

// One entry per instance id > 0 in `labels` (.label values), sorted by id: the majority raw
// class of its points, point count, centroid and box in `sensor_points`' frame. Velocities are
// left unset. Throws pls4d::Error (kInvalidArgument) when the counts differ.
std::vector<Instance> summariseInstances(const PointCloud& sensor_points, const std::vector<std::uint32_t>& labels);

// Velocity of each track from the world position of its centroid in consecutive scans of a
// sequence: v = (c_f - c_prev) / ((f - prev) * scan_period_s), in the current sensor's axes.
// Time comes from frame numbers, not stamps: a replay stamps scans with the time it sends them,
// which at any rate but the sensor's would scale every velocity. A track unseen for more than
// max_gap_frames frames, a new sequence or a replay from an earlier frame starts without one.
class InstanceVelocities {
 public:
  InstanceVelocities(int max_gap_frames, double scan_period_s)
      : max_gap_frames_(max_gap_frames), scan_period_s_(scan_period_s) {}
  // sensor_to_world: the scan's pose (any world frame, as long as it is the same all sequence).
  void update(std::vector<Instance>& instances, const SequenceId& sequence, FrameIndex frame,
              const Pose& sensor_to_world);

 private:
  struct Seen {
    Eigen::Vector3d world_centroid;
    FrameIndex frame;
  };
  int max_gap_frames_;
  double scan_period_s_;
  SequenceId sequence_;
  bool has_frame_ = false;
  FrameIndex last_frame_ = 0;
  std::map<std::uint32_t, Seen> tracks_;
};

}  // namespace pls4d::interop
