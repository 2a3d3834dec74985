// pls4d/stage_timing sample -> transport::StageTiming.
#include "idl_samples.hpp"

using namespace pls4d::fuzz;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  ByteReader in(data, size);
  SampleStorage storage;
  pls4d_msg_StageTiming s{};
  fillHeader(s, in, storage);
  in.chars(s.stage);
  s.processing_ms = in.take<double>();
  s.latency_ms = in.take<double>();
  expectOnlyPls4dErrors([&] {
    const auto m = fromSample<pls4d::transport::StageTiming>(s, "pls4d/stage_timing");
    PLS4D_FUZZ_CHECK(m.stage.size() <= 33 && m.header.sensor_id.size() <= 65);
  });
  return 0;
}
