#include "pls4d/interop/public_output.hpp"

#include "pls4d/interop/labelled_points.hpp"

namespace pls4d::interop {

PublicOutputBuilder::PublicOutputBuilder(const LabelConfig& labels, const PublicOutputOptions& options)
    : labels_(labels), options_(options), velocities_(options.velocity_max_gap_frames, options.scan_period_s) {}

PublicScan PublicOutputBuilder::build(const SensorFrameScan& scan, const std::vector<std::uint32_t>& labels,
                                      std::int64_t stamp_ns) {
  const PointCloud& local = scan.points;
  PublicScan out;
  out.points = makeLabelledPointCloud(local, labels, labels_, stamp_ns, options_.frame_id);
  out.points.is_dense = scan.invalid_points == 0;  // ROS: NaN coordinates mark invalid points
  out.instances.header = out.points.header;
  out.instances.sequence_id = scan.id.sequence;
  out.instances.frame = scan.id.frame;
  out.instances.instances = summariseInstances(local, labels);
  velocities_.update(out.instances.instances, scan.id.sequence, scan.id.frame, scan.pose_in_origin);
  return out;
}

}  // namespace pls4d::interop
