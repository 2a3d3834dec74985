#pragma once
// The public output of one labelled scan: the ROS 2-shaped PointCloud2 and the instance list.
// The same call serves `pls4d run --publish/--record` and the public_output service, so both
// put the same bytes on rt/pls4d/labelled_points.
#include <cstdint>
#include <vector>

#include "pls4d/alignment/aligned_scan.hpp"
#include "pls4d/core/label_config.hpp"
#include "pls4d/interop/instance_summary.hpp"
#include "pls4d/interop/point_cloud2.hpp"
#include "pls4d/interop/public_output_options.hpp"

namespace pls4d::interop {

struct PublicScan {
  PointCloud2 points;
  InstanceArray instances;
};

// Points back in the scan's sensor frame from an aligned scan (inverse of its origin-relative
// pose, in double): within 0.2 mm of the .bin (float32 world coordinates; 0.11 mm at worst on
// the real frames), and the same on every path.
PointCloud sensorPoints(const alignment::AlignedScan& scan);

class PublicOutputBuilder {
 public:
  PublicOutputBuilder(const LabelConfig& labels, const PublicOutputOptions& options);
  // labels: the scan's .label values (raw id | instance << 16), one per point of `scan`;
  // stamp_ns: the scan's time as the pipeline carries it (exact, where scan.stamp is a double).
  // Scans of a sequence in frame order (velocities come from the previous scans).
  PublicScan build(const alignment::AlignedScan& scan, const std::vector<std::uint32_t>& labels,
                   std::int64_t stamp_ns);

 private:
  const LabelConfig& labels_;
  PublicOutputOptions options_;
  InstanceVelocities velocities_;
};

}  // namespace pls4d::interop
