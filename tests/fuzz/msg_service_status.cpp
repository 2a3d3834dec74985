// pls4d/status sample -> transport::ServiceStatus (what `pls4d status` reads from any worker).
#include "idl_samples.hpp"

using namespace pls4d::fuzz;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  ByteReader in(data, size);
  SampleStorage storage;
  pls4d_msg_ServiceStatus s{};
  fillHeader(s, in, storage);
  in.chars(s.service);
  in.chars(s.host);
  s.pid = in.u32();
  in.chars(s.state);
  s.frames_processed = in.take<std::uint64_t>();
  s.frames_dropped = in.take<std::uint64_t>();
  s.started_ns = in.take<std::int64_t>();
  s.stamp_ns = in.take<std::int64_t>();
  s.busy_since_ns = in.take<std::int64_t>();
  in.chars(s.last_error);
  expectOnlyPls4dErrors([&] {
    const auto m = fromSample<pls4d::transport::ServiceStatus>(s, "pls4d/status");
    PLS4D_FUZZ_CHECK(m.service.size() <= 32 && m.host.size() <= 64 && m.state.size() <= 16 &&
                     m.last_error.size() <= 256);
  });
  return 0;
}
