#include "pls4d/service/logging.hpp"

#include <spdlog/spdlog.h>

#include "pls4d/core/error.hpp"

namespace pls4d::service {

spdlog::level::level_enum parseLogLevel(const std::string& level, const std::string& where) {
  const auto parsed = spdlog::level::from_str(level);
  // from_str maps unknown names to off; only "off" itself may mean off.
  if (parsed == spdlog::level::off && level != "off")
    throw Error(ErrorCode::kConfig, where, "'" + level + "' is not trace, debug, info, warn, error or off");
  return parsed;
}

void setupLogging(const std::string& service, const std::string& level) {
  spdlog::set_level(parseLogLevel(level, "log_level"));
  spdlog::set_pattern("[%Y-%m-%d %H:%M:%S.%e] [" + service + "] [%^%l%$] %v");
}

}  // namespace pls4d::service
