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
  const std::uint8_t dim = in.u8();
  s.feature_dim = dim < 240 ? 1 : dim < 248 ? dim % 4 : in.u32();
  storage.set(s.scan_frames, scanFrames(in, s.header.frame, in.lengthNear(s.num_scans < 16 ? s.num_scans : 1)));
  storage.set(s.xyzt, xyztValues(in, in.lengthNear(n * 4)));
  storage.fill<std::uint32_t>(s.source_index, in, in.lengthNear(n));
  storage.fill<float>(s.features, in, in.lengthNear(n * (s.feature_dim < 4 ? s.feature_dim : 1)));
  s.current_scan_size = in.flag() ? in.u32() : static_cast<std::uint32_t>(in.lengthNear(n));
  s.skipped = in.flag();
  expectOnlyPls4dErrors([&] {
    const auto m = fromSample<pls4d::transport::Volume4D>(s, "pls4d/volume");
    const auto v = pls4d::service::toVolume(m);
    PLS4D_FUZZ_CHECK(v.xyz.size() == 3 * v.size() && v.z_sensor.size() == v.size());
    PLS4D_FUZZ_CHECK(v.source_frame.size() == v.size() && v.source_index.size() == v.size());
    PLS4D_FUZZ_CHECK(v.scan_begin.size() == v.frames.size() + 1 && v.scan_begin.back() == v.size());
  });
  return 0;
}
