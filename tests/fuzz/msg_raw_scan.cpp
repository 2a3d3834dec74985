// pls4d/raw_scan sample -> transport::RawScan (the point cloud scan_ingest publishes).
#include "idl_samples.hpp"

using namespace pls4d::fuzz;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  ByteReader in(data, size);
  SampleStorage storage;
  pls4d_msg_RawScan s{};
  fillHeader(s, in, storage);
  const std::size_t n = pointCount(in);
  storage.fill<float>(s.xyzr, in, in.lengthNear(n * 4));
  storage.fill<float>(s.time, in, in.flag() ? 0 : in.lengthNear(n));
  expectOnlyPls4dErrors([&] {
    const auto m = fromSample<pls4d::transport::RawScan>(s, "pls4d/raw_scan");
    PLS4D_FUZZ_CHECK(m.cloud.size() * 4 == s.xyzr._length);
    PLS4D_FUZZ_CHECK(m.cloud.time().empty() || m.cloud.time().size() == m.cloud.size());
  });
  return 0;
}
