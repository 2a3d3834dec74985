// pls4d/metrics sample -> transport::MetricsReport (names and values that disagree in length,
// names without their NUL).
#include "idl_samples.hpp"

using namespace pls4d::fuzz;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  ByteReader in(data, size);
  SampleStorage storage;
  pls4d_msg_MetricsReport s{};
  fillHeader(s, in, storage);
  s.frames_evaluated = in.u32();
  const std::size_t n = in.u8() % 64;
  storage.fill<std::array<char, 33>>(s.names, in, n);
  storage.fill<double>(s.values, in, in.lengthNear(n));
  expectOnlyPls4dErrors([&] {
    const auto m = fromSample<pls4d::transport::MetricsReport>(s, "pls4d/metrics");
    PLS4D_FUZZ_CHECK(m.names.size() == m.values.size());
    for (const auto& name : m.names) PLS4D_FUZZ_CHECK(name.size() <= 33);
  });
  return 0;
}
