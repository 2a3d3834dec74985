// pls4d/feedback sample -> transport::ScanFeedback -> the sampler's predictions of a past scan
// (toPredictions).
#include "idl_samples.hpp"
#include "pls4d/service/stage_messages.hpp"

using namespace pls4d::fuzz;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  ByteReader in(data, size);
  SampleStorage storage;
  pls4d_msg_ScanFeedback s{};
  fillHeader(s, in, storage);
  const std::size_t n = pointCount(in);
  storage.set(s.semantic_class, learningClasses(in, in.lengthNear(n)));
  storage.fill<float>(s.objectness, in, in.lengthNear(n));
  s.skipped = in.flag();
  expectOnlyPls4dErrors([&] {
    const auto m = fromSample<pls4d::transport::ScanFeedback>(s, "pls4d/feedback");
    const auto p = pls4d::service::toPredictions(m);
    PLS4D_FUZZ_CHECK(p.objectness.size() == p.learning_class.size());
  });
  return 0;
}
