#pragma once
// DDS samples (the idlc C structs) built from fuzz bytes, as a reader's take() hands them to
// libs/transport: every sequence's _length is the true size of its buffer (the deserialiser
// guarantees that much), but the lengths of different fields, the dims and counts are
// whatever the bytes say. No DDS participant is involved.
#include <array>
#include <cmath>
#include <cstdint>
#include <deque>
#include <string>
#include <type_traits>
#include <vector>

#include "convert.hpp"  // libs/transport/src: fromIdl, checkSchemaVersion
#include "fuzz_support.hpp"

namespace pls4d::fuzz {

// Owns the buffers the sample's sequences point into, for as long as the sample is used.
class SampleStorage {
 public:
  // Points seq at `count` values read from the input (a null buffer when empty, as Cyclone
  // leaves an empty sequence).
  template <typename T, typename Seq>
  void fill(Seq& seq, ByteReader& in, std::size_t count) {
    set(seq, in.values<T>(count));
  }
  template <typename T, typename Seq>
  void set(Seq& seq, std::vector<T> values) {
    auto& buf = keep(std::move(values));
    seq._maximum = seq._length = static_cast<std::uint32_t>(buf.size());
    seq._buffer = buf.empty() ? nullptr : reinterpret_cast<decltype(seq._buffer)>(buf.data());
    seq._release = false;
  }

  // A NUL-terminated string owned here, or null (odd byte), as a C string field may be.
  char* cString(ByteReader& in) {
    if (in.flag()) return nullptr;
    strings_.push_back(in.text());
    return strings_.back().data();
  }

  template <typename T>
  std::vector<T>& keep(std::vector<T> v) {
    auto& slot = holder<T>();
    slot.push_back(std::move(v));
    return slot.back();
  }

 private:
  template <typename T>
  std::deque<std::vector<T>>& holder() {
    static_assert(sizeof(T) <= 64, "sample element");
    if constexpr (std::is_same_v<T, float>) return floats_;
    else if constexpr (std::is_same_v<T, std::uint32_t>) return u32s_;
    else if constexpr (std::is_same_v<T, std::uint8_t>) return bytes_;
    else if constexpr (std::is_same_v<T, double>) return doubles_;
    else if constexpr (std::is_same_v<T, pls4d_msg_StageStamp>) return stamps_;
    else if constexpr (std::is_same_v<T, sensor_msgs_msg_dds__PointField_>) return fields_;
    else if constexpr (std::is_same_v<T, pls4d_msgs_msg_dds__Instance_>) return instances_;
    else return names_;
  }
  std::deque<std::vector<float>> floats_;
  std::deque<std::vector<std::uint32_t>> u32s_;
  std::deque<std::vector<std::uint8_t>> bytes_;
  std::deque<std::vector<double>> doubles_;
  std::deque<std::vector<pls4d_msg_StageStamp>> stamps_;
  std::deque<std::vector<sensor_msgs_msg_dds__PointField_>> fields_;
  std::deque<std::vector<pls4d_msgs_msg_dds__Instance_>> instances_;
  std::deque<std::vector<std::array<char, 33>>> names_;
  std::deque<std::string> strings_;
};

// sensor_id and the pls4d Header: mostly the current schema version (so conversion goes on
// past the version check), up to 31 trace entries (the IDL bound is 16).
template <typename Sample>
void fillHeader(Sample& s, ByteReader& in, SampleStorage& storage) {
  in.chars(s.sensor_id);
  const std::uint8_t version = in.u8();
  s.header.schema_version = version < 240 ? transport::kSchemaVersion : version;
  in.chars(s.header.sequence_id);
  s.header.frame = in.u32();
  s.header.sensor_stamp_ns = in.take<std::int64_t>();
  const std::size_t trace = in.u8() % 32;
  auto& stamps = storage.keep(std::vector<pls4d_msg_StageStamp>(trace));
  for (auto& st : stamps) {
    in.chars(st.stage);
    st.received_ns = in.take<std::int64_t>();
    st.published_ns = in.take<std::int64_t>();
  }
  s.header.trace._maximum = s.header.trace._length = static_cast<std::uint32_t>(stamps.size());
  s.header.trace._buffer = stamps.empty() ? nullptr : stamps.data();
  s.header.trace._release = false;
}

// A point count for the per-point arrays: mostly small, now and then up to 4095.
inline std::size_t pointCount(ByteReader& in) {
  const std::uint8_t b = in.u8();
  return b < 224 ? b % 16 : (static_cast<std::size_t>(b - 224) << 7) | (in.u8() & 0x7f);
}

// `count` classes per point: mostly learning classes 0..19, now and then any byte.
inline std::vector<std::uint8_t> learningClasses(ByteReader& in, std::size_t count) {
  std::vector<std::uint8_t> classes(count);
  for (auto& c : classes) {
    const std::uint8_t b = in.u8();
    c = b < 240 ? b % 20 : b;
  }
  return classes;
}

// A current scan's invalid raw indices: `count` values, mostly ascending below `below` (what a
// sampler sends), now and then any values.
inline std::vector<std::uint32_t> ascendingIndices(ByteReader& in, std::size_t count, std::uint32_t below) {
  if (in.flag()) return in.values<std::uint32_t>(count);
  std::vector<std::uint32_t> v(count);
  std::uint32_t next = 0;
  for (auto& x : v) {
    next += in.u8() % 4;
    x = below > 0 ? next % below : next;
    ++next;
  }
  return v;
}

// A 3x4 row-major pose: mostly a rotation about z with any translation (what an aligner
// sends), now and then any doubles.
inline void poseValues(ByteReader& in, double (&m)[12]) {
  if (in.flag()) {
    for (double& v : m) v = in.take<double>();
    return;
  }
  const double a = in.u8() * 0.025;
  const double c = std::cos(a), s = std::sin(a);
  const double r[9] = {c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0};
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < 3; ++col) m[row * 4 + col] = r[row * 3 + col];
    m[row * 4 + 3] = static_cast<double>(in.take<float>());
  }
}

// A window's scan_frames: mostly `count` consecutive frames back from the header's (what a
// sampler sends), now and then any values. At most 16: the sequence's bound, which Cyclone's
// deserialiser enforces.
inline std::vector<std::uint32_t> scanFrames(ByteReader& in, std::uint32_t frame, std::size_t count) {
  count = count < 16 ? count : 16;
  if (in.flag()) return in.values<std::uint32_t>(count);
  std::vector<std::uint32_t> frames(count);
  for (std::size_t o = 0; o < count; ++o) frames[o] = frame - static_cast<std::uint32_t>(o);
  return frames;
}

// Points per scan of a window of `scans` (at most 16): mostly `points` shared out in order,
// now and then any values.
inline std::vector<std::uint32_t> scanCounts(ByteReader& in, std::size_t points, std::size_t scans) {
  scans = scans < 16 ? scans : 16;
  if (in.flag()) return in.values<std::uint32_t>(scans);
  std::vector<std::uint32_t> counts(scans, 0);
  for (std::size_t o = 0; o < scans && points > 0; ++o) {
    const std::size_t c = o + 1 == scans ? points : in.u8() % (points + 1);
    counts[o] = static_cast<std::uint32_t>(c);
    points -= c;
  }
  return counts;
}

// A dimension field: mostly small, sometimes any 32-bit value.
inline std::uint32_t dimension(ByteReader& in) {
  const std::uint8_t b = in.u8();
  return b < 248 ? b % 8 : in.u32();
}

// What a reader does with a sample: version check, then conversion (both may throw Error).
template <typename Message, typename Sample>
Message fromSample(const Sample& s, const std::string& topic) {
  transport::detail::checkSchemaVersion(s, topic);
  Message m;
  transport::detail::fromIdl(s, m, topic);
  return m;
}

}  // namespace pls4d::fuzz
