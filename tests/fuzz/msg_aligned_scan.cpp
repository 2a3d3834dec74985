// pls4d/aligned_scan sample -> transport::AlignedScan -> alignment::AlignedScan (toAlignedScan,
// the volume sampler's input).
#include "idl_samples.hpp"
#include "pls4d/service/stage_messages.hpp"

using namespace pls4d::fuzz;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  ByteReader in(data, size);
  SampleStorage storage;
  pls4d_msg_AlignedScan s{};
  fillHeader(s, in, storage);
  const std::size_t n = pointCount(in);
  storage.fill<float>(s.xyzr, in, in.lengthNear(n * 4));
  storage.fill<float>(s.time, in, in.flag() ? 0 : in.lengthNear(n));
  for (double& v : s.pose) v = in.take<double>();
  for (double& v : s.origin) v = in.take<double>();
  expectOnlyPls4dErrors([&] {
    const auto m = fromSample<pls4d::transport::AlignedScan>(s, "pls4d/aligned_scan");
    const auto scan = pls4d::service::toAlignedScan(m);
    PLS4D_FUZZ_CHECK(scan.size() == m.cloud.size() && scan.invalid_points <= scan.size());
  });
  return 0;
}
