#include "pls4d/core/error.hpp"

namespace pls4d {

const char* toString(ErrorCode code) {
  switch (code) {
    case ErrorCode::kIo: return "io";
    case ErrorCode::kFormat: return "format";
    case ErrorCode::kMismatch: return "mismatch";
    case ErrorCode::kConfig: return "config";
    case ErrorCode::kInvalidArgument: return "invalid-argument";
    case ErrorCode::kTransport: return "transport";
    case ErrorCode::kModel: return "model";
  }
  return "unknown";
}

Error::Error(ErrorCode code, std::string where, const std::string& message)
    : std::runtime_error(where.empty() ? message : where + ": " + message),
      code_(code),
      where_(std::move(where)),
      message_(message) {}

}  // namespace pls4d
