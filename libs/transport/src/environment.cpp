#include "pls4d/transport/environment.hpp"

#include <cctype>
#include <cstdlib>
#include <fstream>
#include <regex>
#include <sstream>

#include <spdlog/spdlog.h>

#include "pls4d/core/error.hpp"
#include "pls4d/core/paths.hpp"

namespace pls4d::transport {
namespace {

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error(ErrorCode::kIo, path, "cannot open");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string xmlPath(const EnvironmentOptions& options) {
  return options.cyclonedds_xml.empty() ? configPath("cyclonedds.xml") : options.cyclonedds_xml;
}

void checkOne(const std::string& proc_path, const std::string& sysctl, std::uint64_t required,
              const std::string& element, const std::string& xml) {
  if (required == 0) return;
  std::ifstream in(proc_path);
  if (!in) {
    spdlog::debug("{} not readable: socket-buffer check skipped", proc_path);
    return;
  }
  std::uint64_t limit = 0;
  if (!(in >> limit)) throw Error(ErrorCode::kFormat, proc_path, "expected a number of bytes");
  if (limit >= required) return;
  throw Error(ErrorCode::kTransport, proc_path,
              sysctl + " is " + std::to_string(limit) + " bytes but " + xml + " asks for at least " +
                  std::to_string(required) + " (Internal/" + element +
                  " min), so Cyclone DDS would refuse to start. Fix: `sudo sysctl -w " + sysctl + "=" +
                  std::to_string(required) + "` (persist it in /etc/sysctl.d/), or lower the min attribute of <" +
                  element + "> in " + xml + " (large scans may then be lost)");
}

}  // namespace

std::uint64_t parseMemorySize(const std::string& text, const std::string& where) {
  static const std::regex re(R"(\s*([0-9]+)\s*([A-Za-z]*)\s*)");
  std::smatch m;
  if (!std::regex_match(text, m, re)) throw Error(ErrorCode::kConfig, where, "'" + text + "' is not a memory size");
  const std::uint64_t value = std::stoull(m[1].str());
  std::string unit = m[2].str();
  for (auto& c : unit) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  // Cyclone DDS reads kB/KiB, MB/MiB, GB/GiB all as binary multiples.
  if (unit.empty() || unit == "b") return value;
  if (unit == "kb" || unit == "kib") return value << 10;
  if (unit == "mb" || unit == "mib") return value << 20;
  if (unit == "gb" || unit == "gib") return value << 30;
  throw Error(ErrorCode::kConfig, where, "unknown unit '" + m[2].str() + "' in '" + text + "'");
}

std::uint64_t configuredBufferMin(const std::string& xml_path, const std::string& element) {
  const std::string xml = readFile(xml_path);
  const std::regex re("<" + element + R"re([^>]*\bmin\s*=\s*"([^"]*)")re");
  std::smatch m;
  if (!std::regex_search(xml, m, re)) return 0;
  return parseMemorySize(m[1].str(), xml_path + ": " + element + "@min");
}

void checkSocketBufferLimits(const EnvironmentOptions& options) {
  const std::string xml = xmlPath(options);
  checkOne(options.rmem_max_path, "net.core.rmem_max", configuredBufferMin(xml, "SocketReceiveBufferSize"),
           "SocketReceiveBufferSize", xml);
  checkOne(options.wmem_max_path, "net.core.wmem_max", configuredBufferMin(xml, "SocketSendBufferSize"),
           "SocketSendBufferSize", xml);
}

void prepareTransport(const EnvironmentOptions& options) {
  const char* uri = std::getenv("CYCLONEDDS_URI");
  if (uri == nullptr || *uri == '\0') {
    const std::string xml = xmlPath(options);
    if (!std::ifstream(xml)) throw Error(ErrorCode::kIo, xml, "Cyclone DDS configuration not found");
    setenv("CYCLONEDDS_URI", ("file://" + xml).c_str(), 1);
    checkSocketBufferLimits(options);
    return;
  }
  // A user-supplied configuration: check it when it is a plain file of ours.
  std::string path = uri;
  if (path.rfind("file://", 0) == 0) path = path.substr(7);
  if (path.find('<') == std::string::npos && std::ifstream(path)) {
    EnvironmentOptions o = options;
    o.cyclonedds_xml = path;
    checkSocketBufferLimits(o);
  }
}

}  // namespace pls4d::transport
