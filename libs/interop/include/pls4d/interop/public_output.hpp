#pragma once
// The public output of one labelled scan: the ROS 2-shaped PointCloud2 and the instance list.
// The same call serves `pls4d run --publish/--record` and the public_output service, so both
// put the same bytes on rt/pls4d/labelled_points.
#include <cstdint>
#include <vector>

#include "pls4d/core/ids.hpp"
#include "pls4d/core/label_config.hpp"
#include "pls4d/core/point_cloud.hpp"
#include "pls4d/core/pose.hpp"
#include "pls4d/interop/instance_summary.hpp"
#include "pls4d/interop/point_cloud2.hpp"
#include "pls4d/interop/public_output_options.hpp"

namespace pls4d::interop {

struct PublicScan {
  PointCloud2 points;
  InstanceArray instances;
};

// One scan as the public output sends it: its points in the sensor frame exactly as the sensor
// gave them, NaN where the aligner's validity range drops them (alignment::keepValidityRange),
// and its pose in the sequence's common frame (the instances' velocities are world motion).
// Both paths (the runner and the public_output service) have the raw scan, so neither moves the
// points to the world and back.
struct SensorFrameScan {
  FrameId id;
  PointCloud points;
  Pose pose_in_origin = Pose::Identity();  // sensor to origin-relative world
  std::size_t invalid_points = 0;
};

class PublicOutputBuilder {
 public:
  PublicOutputBuilder(const LabelConfig& labels, const PublicOutputOptions& options);
  // labels: the scan's .label values (raw id | instance << 16), one per point of `scan`;
  // stamp_ns: the scan's time as the pipeline carries it.
  // Scans of a sequence in frame order (velocities come from the previous scans).
  PublicScan build(const SensorFrameScan& scan, const std::vector<std::uint32_t>& labels, std::int64_t stamp_ns);

 private:
  const LabelConfig& labels_;
  PublicOutputOptions options_;
  InstanceVelocities velocities_;
};

}  // namespace pls4d::interop
