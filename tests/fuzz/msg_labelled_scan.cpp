// pls4d/labelled_scan sample -> transport::LabelledScan -> the prediction files' labels
// (toRawLabels).
#include "idl_samples.hpp"
#include "pls4d/core/label_config.hpp"
#include "pls4d/service/stage_messages.hpp"

using namespace pls4d::fuzz;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const pls4d::LabelConfig labels = pls4d::LabelConfig::loadDefault();
  ByteReader in(data, size);
  SampleStorage storage;
  pls4d_msg_LabelledScan s{};
  fillHeader(s, in, storage);
  const std::size_t n = pointCount(in);
  storage.set(s.semantic_class, learningClasses(in, in.lengthNear(n)));
  storage.fill<std::uint32_t>(s.instance_id, in, in.lengthNear(n));
  s.invalid_points = in.u32();
  s.skipped = in.flag();
  expectOnlyPls4dErrors([&] {
    const auto m = fromSample<pls4d::transport::LabelledScan>(s, "pls4d/labelled_scan");
    expectOnlyPls4dErrors([&] {
      const auto raw = pls4d::service::toRawLabels(m, labels);
      PLS4D_FUZZ_CHECK(raw.size() == m.semantic_class.size());
    });
  });
  return 0;
}
