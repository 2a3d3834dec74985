#include "pls4d/transport/environment.hpp"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <regex>
#include <sstream>
#include <vector>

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

std::optional<std::uint64_t> readLimit(const std::string& proc_path) {
  std::ifstream in(proc_path);
  if (!in) {
    spdlog::debug("{} not readable: socket-buffer check skipped", proc_path);
    return std::nullopt;
  }
  std::uint64_t limit = 0;
  if (!(in >> limit)) throw Error(ErrorCode::kFormat, proc_path, "expected a number of bytes");
  return limit;
}

// A kernel cap below what the config asks for.
struct LowCap {
  std::string proc_path, sysctl, element;
  std::uint64_t limit = 0, wanted = 0;
};

// A `min` above the kernel's cap makes Cyclone refuse to start: an error. A `max` above it only
// gets smaller buffers: returned, for one warning that says how to raise the caps.
std::optional<LowCap> checkOne(const std::string& proc_path, const std::string& sysctl, const std::string& element,
                               const std::string& xml) {
  const std::uint64_t min = configuredBufferSize(xml, element, "min");
  const std::uint64_t max = configuredBufferSize(xml, element, "max");
  if (min == 0 && max == 0) return std::nullopt;
  const auto limit = readLimit(proc_path);
  if (!limit) return std::nullopt;
  if (*limit < min) {
    throw Error(ErrorCode::kTransport, proc_path,
                sysctl + " is " + std::to_string(*limit) + " bytes but " + xml + " asks for at least " +
                    std::to_string(min) + " (Internal/" + element + " min), so Cyclone DDS would refuse to start. Fix: " +
                    "`sudo sysctl -w " + sysctl + "=" + std::to_string(std::max(min, max)) +
                    "` (persist it in /etc/sysctl.d/), or use max instead of min in <" + element + "> of " + xml);
  }
  if (*limit < max) return LowCap{proc_path, sysctl, element, *limit, max};
  return std::nullopt;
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

std::uint64_t configuredBufferSize(const std::string& xml_path, const std::string& element,
                                   const std::string& attribute) {
  const std::string xml = readFile(xml_path);
  const std::regex re("<" + element + R"re([^>]*\b)re" + attribute + R"re(\s*=\s*"([^"]*)")re");
  std::smatch m;
  if (!std::regex_search(xml, m, re)) return 0;
  return parseMemorySize(m[1].str(), xml_path + ": " + element + "@" + attribute);
}

std::vector<std::string> checkSocketBufferLimits(const EnvironmentOptions& options) {
  const std::string xml = xmlPath(options);
  std::vector<LowCap> low;
  if (auto c = checkOne(options.rmem_max_path, "net.core.rmem_max", "SocketReceiveBufferSize", xml)) low.push_back(*c);
  if (auto c = checkOne(options.wmem_max_path, "net.core.wmem_max", "SocketSendBufferSize", xml)) low.push_back(*c);
  if (low.empty()) return {};
  std::string caps, fix;
  for (const auto& c : low) {
    caps += (caps.empty() ? "" : "; ") + c.proc_path + " (" + c.sysctl + ") is " + std::to_string(c.limit) +
            " bytes, below the " + std::to_string(c.wanted) + " of <" + c.element + " max>";
    fix += " " + c.sysctl + "=" + std::to_string(c.wanted);
  }
  return {caps + " in " + xml +
          ": DDS runs with smaller socket buffers (large samples are retransmitted more often, latency rises). "
          "Raise the kernel's caps: `sudo sysctl -w" + fix +
          "` (persist in /etc/sysctl.d/; scripts/setup does both when run as root)"};
}

void prepareTransport(const EnvironmentOptions& options) {
  const char* uri = std::getenv("CYCLONEDDS_URI");
  std::vector<std::string> warnings;
  if (uri == nullptr || *uri == '\0') {
    const std::string xml = xmlPath(options);
    if (!std::ifstream(xml)) throw Error(ErrorCode::kIo, xml, "Cyclone DDS configuration not found");
    setenv("CYCLONEDDS_URI", ("file://" + xml).c_str(), 1);
    warnings = checkSocketBufferLimits(options);
  } else {
    // A user-supplied configuration: check it when it is a plain file.
    std::string path = uri;
    if (path.rfind("file://", 0) == 0) path = path.substr(7);
    if (path.find('<') == std::string::npos && std::ifstream(path)) {
      EnvironmentOptions o = options;
      o.cyclonedds_xml = path;
      warnings = checkSocketBufferLimits(o);
    }
  }
  for (const auto& w : warnings) spdlog::warn("{}", w);
}

}  // namespace pls4d::transport
