// rt/pls4d/labelled_points sample (sensor_msgs/PointCloud2) -> interop::PointCloud2, then
// every point read back with labelledPointAt: width, height, point_step, row_step and the data
// length disagree, fields have any name, offset and type.
#include "idl_samples.hpp"
#include "pls4d/interop/labelled_points.hpp"

using namespace pls4d::fuzz;

namespace {

const char* const kFieldNames[] = {"x", "y", "z", "intensity", "label", "rgb"};

std::uint32_t smallOrAny(ByteReader& in, std::uint32_t typical) {
  const std::uint8_t b = in.u8();
  return b < 128 ? typical : b < 240 ? b % 32 : in.u32();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  ByteReader in(data, size);
  SampleStorage storage;
  sensor_msgs_msg_dds__PointCloud2_ s{};
  s.header_.stamp_.sec_ = in.take<std::int32_t>();
  s.header_.stamp_.nanosec_ = in.u32();
  s.header_.frame_id_ = storage.cString(in);
  const std::size_t points = pointCount(in);
  s.height_ = smallOrAny(in, 1);
  s.width_ = smallOrAny(in, static_cast<std::uint32_t>(points));
  std::vector<sensor_msgs_msg_dds__PointField_> fields(in.u8() % 9);
  for (std::size_t i = 0; i < fields.size(); ++i) {
    auto& f = fields[i];
    const std::uint8_t pick = in.u8();
    f.name_ = pick < 200 ? const_cast<char*>(kFieldNames[pick % 6]) : storage.cString(in);
    f.offset_ = smallOrAny(in, static_cast<std::uint32_t>(4 * i));
    f.datatype_ = in.u8();
    f.count_ = smallOrAny(in, 1);
  }
  storage.set(s.fields_, std::move(fields));
  s.is_bigendian_ = in.flag();
  s.point_step_ = smallOrAny(in, pls4d::interop::kLabelledPointStep);
  s.row_step_ = smallOrAny(in, s.point_step_ * s.width_);
  const std::uint64_t consistent = static_cast<std::uint64_t>(s.row_step_) * s.height_;
  storage.fill<std::uint8_t>(s.data_, in, in.lengthNear(consistent <= (1u << 16) ? consistent : 24));
  s.is_dense_ = in.flag();
  expectOnlyPls4dErrors([&] {
    const auto cloud = fromSample<pls4d::transport::PointCloud2>(s, "rt/pls4d/labelled_points");
    PLS4D_FUZZ_CHECK(cloud.data.size() == static_cast<std::uint64_t>(cloud.row_step) * cloud.height);
    const std::size_t n = std::min<std::size_t>(static_cast<std::size_t>(cloud.width) * cloud.height, 256);
    for (std::size_t i = 0; i < n; ++i)
      expectOnlyPls4dErrors([&] { pls4d::interop::labelledPointAt(cloud, i); });
  });
  return 0;
}
