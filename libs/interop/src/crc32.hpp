#pragma once
// CRC-32 (ISO-HDLC, reflected polynomial 0xEDB88320: the one of zlib, PNG and MCAP).
#include <cstddef>
#include <cstdint>

namespace pls4d::interop {

// zlib-style running value: start from 0, feed the previous result back to continue.
std::uint32_t crc32Update(std::uint32_t crc, const void* data, std::size_t size);

}  // namespace pls4d::interop
