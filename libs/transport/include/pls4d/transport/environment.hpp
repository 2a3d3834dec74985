#pragma once
#include <cstdint>
#include <string>

namespace pls4d::transport {

// Where the start-up check looks; injectable so tests can fake /proc.
struct EnvironmentOptions {
  std::string cyclonedds_xml;  // empty = configPath("cyclonedds.xml")
  std::string rmem_max_path = "/proc/sys/net/core/rmem_max";
  std::string wmem_max_path = "/proc/sys/net/core/wmem_max";
};

// Called by every service (and test) before the first Participant: points CYCLONEDDS_URI at
// the shipped loopback config unless the user set it, then checks socket-buffer limits.
void prepareTransport(const EnvironmentOptions& options = {});

// Cyclone refuses to create a participant when the kernel caps socket buffers below the
// config's SocketReceiveBufferSize/SocketSendBufferSize min; this check says what to change
// instead: throws Error(kTransport) naming the /proc file, both sizes, the sysctl command and
// the config element. A missing /proc file (non-Linux) is skipped.
void checkSocketBufferLimits(const EnvironmentOptions& options);

// The `min` attribute of an element of the Cyclone XML, in bytes (0 when absent).
// Throws Error(kConfig) for an unparsable size.
std::uint64_t configuredBufferMin(const std::string& xml_path, const std::string& element);
// Parses a Cyclone memory size ("4MB", "4 MiB", "65000B", "64kB"); binary multiples.
std::uint64_t parseMemorySize(const std::string& text, const std::string& where);

}  // namespace pls4d::transport
