#pragma once
#include <cstdint>
#include <string>

namespace pls4d::transport {

// Turns a negative DDS return code or handle into pls4d::Error(kTransport): "<where>: <what>
// failed: <dds_strretcode>". Returns rc unchanged when it is not an error.
std::int32_t checkDds(std::int32_t rc, const std::string& where, const std::string& what);

}  // namespace pls4d::transport
