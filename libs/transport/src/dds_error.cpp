#include "pls4d/transport/dds_error.hpp"

#include <dds/dds.h>

#include "pls4d/core/error.hpp"

namespace pls4d::transport {

std::int32_t checkDds(std::int32_t rc, const std::string& where, const std::string& what) {
  if (rc >= 0) return rc;
  throw Error(ErrorCode::kTransport, where, what + " failed: " + dds_strretcode(-rc));
}

}  // namespace pls4d::transport
