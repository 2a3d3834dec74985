// pls4d/raw_scan and pls4d/scan_pose samples -> transport::RawScan and ScanPose ->
// alignment::AlignedScan (toAlignedScan: the sampler's and public_output's input).
#include <cstring>

#include "idl_samples.hpp"
#include "pls4d/service/stage_messages.hpp"

using namespace pls4d::fuzz;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  ByteReader in(data, size);
  SampleStorage storage;
  pls4d_msg_RawScan raw{};
  fillHeader(raw, in, storage);
  const std::size_t n = pointCount(in);
  storage.fill<float>(raw.xyzr, in, in.lengthNear(n * 4));
  storage.fill<float>(raw.time, in, in.flag() ? 0 : in.lengthNear(n));
  pls4d_msg_ScanPose pose{};
  // Mostly the raw scan's own frame (what ego_align sends), now and then another.
  if (in.flag()) {
    fillHeader(pose, in, storage);
  } else {
    std::memcpy(pose.sensor_id, raw.sensor_id, sizeof(pose.sensor_id));
    pose.header = raw.header;
  }
  poseValues(in, pose.pose);
  for (double& v : pose.origin) v = in.flag() ? in.take<double>() : static_cast<double>(in.take<float>());
  pose.min_range = in.flag() ? in.take<double>() : in.u8() * 0.01;
  pose.max_range = in.flag() ? in.take<double>() : in.u8() * 1.0;
  expectOnlyPls4dErrors([&] {
    const auto r = fromSample<pls4d::transport::RawScan>(raw, "pls4d/raw_scan");
    const auto p = fromSample<pls4d::transport::ScanPose>(pose, "pls4d/scan_pose");
    const auto scan = pls4d::service::toAlignedScan(r, p);
    PLS4D_FUZZ_CHECK(scan.size() == r.cloud.size() && scan.invalid_points <= scan.size());
    for (std::size_t i = 0; i < scan.size(); ++i)  // a point kept was inside the range
      PLS4D_FUZZ_CHECK(!scan.valid(i) || r.cloud.xyz(i).cast<double>().norm() <= p.max_range * (1 + 1e-9) + 1e-9);
  });
  return 0;
}
