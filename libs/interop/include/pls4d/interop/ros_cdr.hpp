#pragma once
// ROS 2 serialized messages: the bytes rmw_cyclonedds puts on the wire and `ros2 bag` stores,
// i.e. the 4-byte encapsulation header 00 01 00 00 (CDR_LE) followed by classic CDR (XCDR1,
// @final types) in little-endian, aligned relative to the byte after the header, then zeros up
// to a multiple of 4 bytes as rmw_cyclonedds's serdata pads it (the options bytes stay 0; its
// rmw_serialize gives the same bytes without that padding).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "pls4d/interop/point_cloud2.hpp"

namespace pls4d::interop {

std::vector<std::uint8_t> encodeCdr(const PointCloud2& message);
std::vector<std::uint8_t> encodeCdr(const InstanceArray& message);

// The inverse of encodeCdr, for the readers that have no DDS and for tests. Throws pls4d::Error
// (kFormat, where "CDR <type>") on anything but little-endian CDR, on truncated input, on lengths
// or counts larger than the bytes left, on bools other than 0/1, on strings without their NUL and
// on more than 3 trailing bytes (so with or without the padding). Never reads outside
// [data, data + size).
PointCloud2 decodePointCloud2Cdr(const std::uint8_t* data, std::size_t size);
InstanceArray decodeInstanceArrayCdr(const std::uint8_t* data, std::size_t size);

inline PointCloud2 decodePointCloud2Cdr(const std::vector<std::uint8_t>& bytes) {
  return decodePointCloud2Cdr(bytes.data(), bytes.size());
}
inline InstanceArray decodeInstanceArrayCdr(const std::vector<std::uint8_t>& bytes) {
  return decodeInstanceArrayCdr(bytes.data(), bytes.size());
}

}  // namespace pls4d::interop
