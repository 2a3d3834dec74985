// pls4d/volume sample -> transport::Volume4D -> volume::Volume (toVolume, the inference
// service's input), with counts and dims that disagree with the arrays.
#include "idl_samples.hpp"
#include "pls4d/service/stage_messages.hpp"

using namespace pls4d::fuzz;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  ByteReader in(data, size);
  SampleStorage storage;
  pls4d_msg_Volume4D s{};
  fillHeader(s, in, storage);
  const std::size_t n = pointCount(in);
  const std::uint8_t scans = in.u8();
  s.num_scans = scans < 240 ? scans % 10 : in.u32();
  storage.set(s.scan_frames, scanFrames(in, s.header.frame, in.lengthNear(s.num_scans < 16 ? s.num_scans : 1)));
  storage.set(s.scan_points, scanCounts(in, n, s.scan_frames._length));
  storage.fill<float>(s.xyz, in, in.lengthNear(n * 3));
  const std::uint32_t current = s.scan_points._length > 0 ? s.scan_points._buffer[0] : 0;
  const std::size_t invalid = in.u8() % 8;
  s.current_scan_size = in.flag() ? in.u32() : static_cast<std::uint32_t>(in.lengthNear(current + invalid));
  storage.set(s.current_invalid, ascendingIndices(in, in.lengthNear(invalid), s.current_scan_size));
  storage.fill<std::uint32_t>(s.past_source_index, in, in.lengthNear(n - (current < n ? current : n)));
  storage.fill<std::uint8_t>(s.remission, in, in.flag() ? 0 : in.lengthNear(n));
  poseValues(in, s.sensor_pose);
  s.skipped = in.flag();
  expectOnlyPls4dErrors([&] {
    const auto m = fromSample<pls4d::transport::Volume4D>(s, "pls4d/volume");
    const auto v = pls4d::service::toVolume(m);
    PLS4D_FUZZ_CHECK(v.xyz.size() == 3 * v.size() && v.z_sensor.size() == v.size());
    PLS4D_FUZZ_CHECK(v.source_frame.size() == v.size() && v.source_index.size() == v.size());
    PLS4D_FUZZ_CHECK(v.remission.empty() || v.remission.size() == v.size());
    PLS4D_FUZZ_CHECK(v.scan_begin.size() == v.frames.size() + 1 && v.scan_begin.back() == v.size());
  });
  return 0;
}
