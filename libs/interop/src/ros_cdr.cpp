#include "pls4d/interop/ros_cdr.hpp"

#include <array>
#include <cstring>
#include <string>
#include <utility>

#include "pls4d/core/error.hpp"

namespace pls4d::interop {
namespace {

constexpr std::size_t kHeaderSize = 4;  // encapsulation kind (2 bytes, big-endian) + options

// Classic CDR writer. Values are copied in host order: every supported host is little-endian,
// which is what the CDR_LE header announces.
class CdrWriter {
 public:
  explicit CdrWriter(std::size_t reserve) {
    out_.reserve(kHeaderSize + reserve);
    out_.insert(out_.end(), {0x00, 0x01, 0x00, 0x00});
  }

  void u8(std::uint8_t v) { out_.push_back(v); }
  void boolean(bool v) { out_.push_back(v ? 1 : 0); }
  void u32(std::uint32_t v) { put(v); }
  void i32(std::int32_t v) { put(v); }
  void f32(float v) { put(v); }
  void string(const std::string& s) {
    u32(static_cast<std::uint32_t>(s.size() + 1));
    out_.insert(out_.end(), s.begin(), s.end());
    out_.push_back(0);
  }
  void bytes(const std::vector<std::uint8_t>& b) {
    u32(static_cast<std::uint32_t>(b.size()));
    out_.insert(out_.end(), b.begin(), b.end());
  }
  void floats3(const std::array<float, 3>& a) {
    for (float v : a) f32(v);
  }
  // Zeros to a multiple of 4, as rmw_cyclonedds sends every sample.
  std::vector<std::uint8_t> take() {
    out_.resize((out_.size() + 3) / 4 * 4, 0);
    return std::move(out_);
  }

 private:
  template <typename T>
  void put(T v) {
    // Alignment counts from the first byte after the encapsulation header.
    while ((out_.size() - kHeaderSize) % sizeof(T) != 0) out_.push_back(0);
    const auto at = out_.size();
    out_.resize(at + sizeof(T));
    std::memcpy(out_.data() + at, &v, sizeof(T));
  }
  std::vector<std::uint8_t> out_;
};

void writeHeader(CdrWriter& w, const RosHeader& h) {
  w.i32(h.stamp.sec);
  w.u32(h.stamp.nanosec);
  w.string(h.frame_id);
}

// Bounds-checked reader: every access first proves that the bytes are there, so a corrupt
// length can only produce an Error, never a read past the buffer or a huge allocation.
class CdrReader {
 public:
  CdrReader(const std::uint8_t* data, std::size_t size, std::string where)
      : data_(data), size_(size), where_(std::move(where)) {
    if (data_ == nullptr && size_ != 0) fail("null data");
    if (size_ < kHeaderSize) fail(std::to_string(size_) + " bytes is shorter than the 4-byte encapsulation header");
    if (data_[0] != 0x00 || data_[1] != 0x01)
      fail("encapsulation " + std::to_string(data_[0]) + " " + std::to_string(data_[1]) +
           " is not CDR_LE (00 01): only little-endian classic CDR is supported");
    pos_ = kHeaderSize;
  }

  std::uint8_t u8(const char* field) {
    need(1, field);
    return data_[pos_++];
  }
  bool boolean(const char* field) {
    const std::uint8_t v = u8(field);
    if (v > 1) fail(std::string(field) + " is " + std::to_string(v) + ", not a bool (0 or 1)", pos_ - 1);
    return v == 1;
  }
  std::uint32_t u32(const char* field) { return get<std::uint32_t>(field); }
  std::int32_t i32(const char* field) { return get<std::int32_t>(field); }
  float f32(const char* field) { return get<float>(field); }
  std::array<float, 3> floats3(const char* field) { return {f32(field), f32(field), f32(field)}; }

  std::string string(const char* field) {
    const std::uint32_t n = u32(field);
    if (n == 0) return {};  // some writers send an empty string without its NUL
    need(n, field);
    if (data_[pos_ + n - 1] != 0) fail(std::string(field) + " does not end with NUL", pos_ + n - 1);
    std::string s(reinterpret_cast<const char*>(data_ + pos_), n - 1);
    pos_ += n;
    return s;
  }
  std::vector<std::uint8_t> bytes(const char* field) {
    const std::uint32_t n = count(field, 1);
    std::vector<std::uint8_t> b(data_ + pos_, data_ + pos_ + n);
    pos_ += n;
    return b;
  }
  // A sequence length, checked against the bytes left at `min_element_size` bytes per element.
  std::uint32_t count(const char* field, std::size_t min_element_size) {
    const std::size_t at = pos_;
    const std::uint32_t n = u32(field);
    if (static_cast<std::uint64_t>(n) * min_element_size > size_ - pos_)
      fail(std::string(field) + " count " + std::to_string(n) + " needs at least " +
               std::to_string(static_cast<std::uint64_t>(n) * min_element_size) + " bytes but " +
               std::to_string(size_ - pos_) + " are left",
           at);
    return n;
  }
  // Up to 3 bytes may follow the last member: the padding to a multiple of 4.
  void finish() {
    if (size_ - pos_ > 3) fail(std::to_string(size_ - pos_) + " bytes left after the message", pos_);
  }

 private:
  template <typename T>
  T get(const char* field) {
    const std::size_t pad = (sizeof(T) - (pos_ - kHeaderSize) % sizeof(T)) % sizeof(T);
    need(pad + sizeof(T), field);
    pos_ += pad;
    T v;
    std::memcpy(&v, data_ + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  void need(std::size_t n, const char* field) {
    if (n > size_ - pos_)
      fail("truncated: " + std::string(field) + " needs " + std::to_string(n) + " bytes but " +
           std::to_string(size_ - pos_) + " are left");
  }
  [[noreturn]] void fail(const std::string& message) const { fail(message, pos_); }
  [[noreturn]] void fail(const std::string& message, std::size_t at) const {
    throw Error(ErrorCode::kFormat, where_,
                message + " (at byte " + std::to_string(at) + " of " + std::to_string(size_) + ")");
  }

  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
  std::string where_;
};

RosHeader readHeader(CdrReader& r) {
  RosHeader h;
  h.stamp.sec = r.i32("header.stamp.sec");
  h.stamp.nanosec = r.u32("header.stamp.nanosec");
  h.frame_id = r.string("header.frame_id");
  return h;
}

// Smallest PointField on the wire: name (4 + 1) + pad 3 + offset 4 + datatype 1 + pad 3 + count 4.
constexpr std::size_t kMinPointFieldSize = 20;
// Instance is fixed-size: 3 uint32, 3 float[3], bool + pad 3, float[3].
constexpr std::size_t kInstanceSize = 64;

}  // namespace

std::vector<std::uint8_t> encodeCdr(const PointCloud2& m) {
  CdrWriter w(64 + m.header.frame_id.size() + m.fields.size() * 32 + m.data.size());
  writeHeader(w, m.header);
  w.u32(m.height);
  w.u32(m.width);
  w.u32(static_cast<std::uint32_t>(m.fields.size()));
  for (const PointField& f : m.fields) {
    w.string(f.name);
    w.u32(f.offset);
    w.u8(f.datatype);
    w.u32(f.count);
  }
  w.boolean(m.is_bigendian);
  w.u32(m.point_step);
  w.u32(m.row_step);
  w.bytes(m.data);
  w.boolean(m.is_dense);
  return w.take();
}

std::vector<std::uint8_t> encodeCdr(const InstanceArray& m) {
  CdrWriter w(64 + m.header.frame_id.size() + m.sequence_id.size() + m.instances.size() * kInstanceSize);
  writeHeader(w, m.header);
  w.string(m.sequence_id);
  w.u32(m.frame);
  w.u32(static_cast<std::uint32_t>(m.instances.size()));
  for (const Instance& i : m.instances) {
    w.u32(i.track_id);
    w.u32(i.semantic_id);
    w.u32(i.point_count);
    w.floats3(i.centroid);
    w.floats3(i.box_min);
    w.floats3(i.box_max);
    w.boolean(i.has_velocity);
    w.floats3(i.velocity);
  }
  return w.take();
}

PointCloud2 decodePointCloud2Cdr(const std::uint8_t* data, std::size_t size) {
  CdrReader r(data, size, "CDR sensor_msgs/msg/PointCloud2");
  PointCloud2 m;
  m.header = readHeader(r);
  m.height = r.u32("height");
  m.width = r.u32("width");
  const std::uint32_t n_fields = r.count("fields", kMinPointFieldSize);
  m.fields.resize(n_fields);
  for (PointField& f : m.fields) {
    f.name = r.string("fields[].name");
    f.offset = r.u32("fields[].offset");
    f.datatype = r.u8("fields[].datatype");
    f.count = r.u32("fields[].count");
  }
  m.is_bigendian = r.boolean("is_bigendian");
  m.point_step = r.u32("point_step");
  m.row_step = r.u32("row_step");
  m.data = r.bytes("data");
  m.is_dense = r.boolean("is_dense");
  r.finish();
  return m;
}

InstanceArray decodeInstanceArrayCdr(const std::uint8_t* data, std::size_t size) {
  CdrReader r(data, size, "CDR pls4d_msgs/msg/InstanceArray");
  InstanceArray m;
  m.header = readHeader(r);
  m.sequence_id = r.string("sequence_id");
  m.frame = r.u32("frame");
  const std::uint32_t n = r.count("instances", kInstanceSize);
  m.instances.resize(n);
  for (Instance& i : m.instances) {
    i.track_id = r.u32("instances[].track_id");
    i.semantic_id = r.u32("instances[].semantic_id");
    i.point_count = r.u32("instances[].point_count");
    i.centroid = r.floats3("instances[].centroid");
    i.box_min = r.floats3("instances[].box_min");
    i.box_max = r.floats3("instances[].box_max");
    i.has_velocity = r.boolean("instances[].has_velocity");
    i.velocity = r.floats3("instances[].velocity");
  }
  r.finish();
  return m;
}

}  // namespace pls4d::interop
