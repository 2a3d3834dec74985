#pragma once
#include <string>

#include <spdlog/common.h>

namespace pls4d::service {

// "info" -> spdlog::level::info; Error(kConfig) naming `where` for anything else.
spdlog::level::level_enum parseLogLevel(const std::string& level, const std::string& where);
// Default logger with the service name in every line: "[time] [scan_ingest] [info] ...".
void setupLogging(const std::string& service, const std::string& level);

}  // namespace pls4d::service
