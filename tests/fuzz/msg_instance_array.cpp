// rt/pls4d/instances sample (pls4d_msgs/InstanceArray) -> interop::InstanceArray.
#include "idl_samples.hpp"

using namespace pls4d::fuzz;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  ByteReader in(data, size);
  SampleStorage storage;
  pls4d_msgs_msg_dds__InstanceArray_ s{};
  s.header_.stamp_.sec_ = in.take<std::int32_t>();
  s.header_.stamp_.nanosec_ = in.u32();
  s.header_.frame_id_ = storage.cString(in);
  s.sequence_id_ = storage.cString(in);
  s.frame_ = in.u32();
  auto instances = in.values<pls4d_msgs_msg_dds__Instance_>(in.u8() % 64);
  for (auto& i : instances) i.has_velocity_ = in.flag();  // the deserialiser gives only 0 or 1
  storage.set(s.instances_, std::move(instances));
  expectOnlyPls4dErrors([&] {
    const auto m = fromSample<pls4d::transport::InstanceArray>(s, "rt/pls4d/instances");
    PLS4D_FUZZ_CHECK(m.instances.size() == s.instances_._length);
  });
  return 0;
}
