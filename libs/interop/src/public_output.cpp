#include "pls4d/interop/public_output.hpp"

#include "pls4d/interop/labelled_points.hpp"

namespace pls4d::interop {

PointCloud sensorPoints(const alignment::AlignedScan& scan) {
  const Pose world_to_sensor = scan.pose_in_origin.inverse();
  PointCloud out(scan.size());
  const float* in = scan.world_points.data();
  float* o = out.data();
  for (std::size_t i = 0; i < scan.size(); ++i, in += 4, o += 4) {
    const Eigen::Vector3d p = world_to_sensor * Eigen::Vector3d(in[0], in[1], in[2]);
    o[0] = static_cast<float>(p.x());
    o[1] = static_cast<float>(p.y());
    o[2] = static_cast<float>(p.z());
    o[3] = in[3];
  }
  return out;
}

PublicOutputBuilder::PublicOutputBuilder(const LabelConfig& labels, const PublicOutputOptions& options)
    : labels_(labels), options_(options), velocities_(options.velocity_max_gap_frames, options.scan_period_s) {}

PublicScan PublicOutputBuilder::build(const alignment::AlignedScan& scan, const std::vector<std::uint32_t>& labels,
                                      std::int64_t stamp_ns) {
  const PointCloud local = sensorPoints(scan);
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
