#pragma once
// DDS sequences over std::vector buffers: borrowed for writing (no copy), copied out on reading.
#include <cstdint>
#include <limits>
#include <vector>

#include "pls4d/core/error.hpp"

namespace pls4d::transport::detail {

// Points a DDS sequence at a vector's buffer without copying; dds_write only reads it.
template <typename Seq, typename T>
void borrow(Seq& seq, const std::vector<T>& v, const char* field) {
  if (v.size() > std::numeric_limits<std::uint32_t>::max())
    throw Error(ErrorCode::kInvalidArgument, field, "too many elements for a DDS sequence");
  seq._maximum = seq._length = static_cast<std::uint32_t>(v.size());
  seq._buffer = const_cast<T*>(v.data());  // NOLINT: read-only use by the serialiser
  seq._release = false;
}

template <typename T, typename Seq>
std::vector<T> copyOut(const Seq& seq) {
  if (seq._length == 0 || seq._buffer == nullptr) return {};
  return std::vector<T>(seq._buffer, seq._buffer + seq._length);
}

}  // namespace pls4d::transport::detail
