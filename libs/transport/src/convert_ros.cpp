// The ROS 2-shaped public outputs <-> their idlc types. Strings are borrowed like vectors:
// dds_write only reads the sample.
#include <cstring>

#include "convert.hpp"
#include "idl_sequence.hpp"

namespace pls4d::transport::detail {
namespace {

char* borrowString(const std::string& s) { return const_cast<char*>(s.c_str()); }  // NOLINT: read only

std::string readString(const char* s) { return s ? std::string(s) : std::string(); }

void toIdl(const interop::RosHeader& h, std_msgs_msg_dds__Header_& out) {
  out.stamp_.sec_ = h.stamp.sec;
  out.stamp_.nanosec_ = h.stamp.nanosec;
  out.frame_id_ = borrowString(h.frame_id);
}

interop::RosHeader fromIdl(const std_msgs_msg_dds__Header_& in) {
  return {{in.stamp_.sec_, in.stamp_.nanosec_}, readString(in.frame_id_)};
}

template <typename T>
void copyArray(std::array<float, 3>& dst, const T (&src)[3]) {
  for (int k = 0; k < 3; ++k) dst[k] = src[k];
}

}  // namespace

void toIdl(const PointCloud2& m, sensor_msgs_msg_dds__PointCloud2_& out, Scratch& scratch) {
  toIdl(m.header, out.header_);
  out.height_ = m.height;
  out.width_ = m.width;
  scratch.fields.resize(m.fields.size());
  for (std::size_t i = 0; i < m.fields.size(); ++i) {
    scratch.fields[i].name_ = borrowString(m.fields[i].name);
    scratch.fields[i].offset_ = m.fields[i].offset;
    scratch.fields[i].datatype_ = m.fields[i].datatype;
    scratch.fields[i].count_ = m.fields[i].count;
  }
  borrow(out.fields_, scratch.fields, "PointCloud2.fields");
  out.is_bigendian_ = m.is_bigendian;
  out.point_step_ = m.point_step;
  out.row_step_ = m.row_step;
  borrow(out.data_, m.data, "PointCloud2.data");
  out.is_dense_ = m.is_dense;
}

void fromIdl(const sensor_msgs_msg_dds__PointCloud2_& in, PointCloud2& out, const std::string& where) {
  out.header = fromIdl(in.header_);
  out.height = in.height_;
  out.width = in.width_;
  out.fields.clear();
  for (std::uint32_t i = 0; i < in.fields_._length; ++i) {
    const auto& f = in.fields_._buffer[i];
    out.fields.push_back({readString(f.name_), f.offset_, f.datatype_, f.count_});
  }
  out.is_bigendian = in.is_bigendian_;
  out.point_step = in.point_step_;
  out.row_step = in.row_step_;
  out.data = copyOut<std::uint8_t>(in.data_);
  out.is_dense = in.is_dense_;
  const auto expected = static_cast<std::uint64_t>(out.row_step) * out.height;
  if (out.data.size() != expected)
    throw Error(ErrorCode::kFormat, where + ".data",
                std::to_string(out.data.size()) + " bytes where row_step x height = " + std::to_string(expected));
}

void toIdl(const InstanceArray& m, pls4d_msgs_msg_dds__InstanceArray_& out, Scratch& scratch) {
  toIdl(m.header, out.header_);
  out.sequence_id_ = borrowString(m.sequence_id);
  out.frame_ = m.frame;
  scratch.instances.resize(m.instances.size());
  for (std::size_t i = 0; i < m.instances.size(); ++i) {
    const interop::Instance& s = m.instances[i];
    auto& d = scratch.instances[i];
    d.track_id_ = s.track_id;
    d.semantic_id_ = s.semantic_id;
    d.point_count_ = s.point_count;
    std::memcpy(d.centroid_, s.centroid.data(), sizeof d.centroid_);
    std::memcpy(d.box_min_, s.box_min.data(), sizeof d.box_min_);
    std::memcpy(d.box_max_, s.box_max.data(), sizeof d.box_max_);
    d.has_velocity_ = s.has_velocity;
    std::memcpy(d.velocity_, s.velocity.data(), sizeof d.velocity_);
  }
  borrow(out.instances_, scratch.instances, "InstanceArray.instances");
}

void fromIdl(const pls4d_msgs_msg_dds__InstanceArray_& in, InstanceArray& out, const std::string&) {
  out.header = fromIdl(in.header_);
  out.sequence_id = readString(in.sequence_id_);
  out.frame = in.frame_;
  out.instances.clear();
  for (std::uint32_t i = 0; i < in.instances_._length; ++i) {
    const auto& s = in.instances_._buffer[i];
    interop::Instance d;
    d.track_id = s.track_id_;
    d.semantic_id = s.semantic_id_;
    d.point_count = s.point_count_;
    copyArray(d.centroid, s.centroid_);
    copyArray(d.box_min, s.box_min_);
    copyArray(d.box_max, s.box_max_);
    d.has_velocity = s.has_velocity_;
    copyArray(d.velocity, s.velocity_);
    out.instances.push_back(d);
  }
}

}  // namespace pls4d::transport::detail
