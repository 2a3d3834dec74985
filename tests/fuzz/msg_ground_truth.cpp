// pls4d/ground_truth sample -> transport::GroundTruthLabels.
#include "idl_samples.hpp"

using namespace pls4d::fuzz;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  ByteReader in(data, size);
  SampleStorage storage;
  pls4d_msg_GroundTruthLabels s{};
  fillHeader(s, in, storage);
  storage.fill<std::uint32_t>(s.labels, in, pointCount(in));
  expectOnlyPls4dErrors([&] {
    const auto m = fromSample<pls4d::transport::GroundTruthLabels>(s, "pls4d/ground_truth");
    PLS4D_FUZZ_CHECK(m.labels.size() == s.labels._length);
  });
  return 0;
}
