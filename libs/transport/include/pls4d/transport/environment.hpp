#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace pls4d::transport {

// Where the start-up check looks; injectable so tests can fake /proc.
struct EnvironmentOptions {
  std::string cyclonedds_xml;  // empty = configPath("cyclonedds.xml")
  std::string rmem_max_path = "/proc/sys/net/core/rmem_max";
  std::string wmem_max_path = "/proc/sys/net/core/wmem_max";
};

// Called by every service (and test) before the first Participant: points CYCLONEDDS_URI at
// the shipped loopback config unless the user set it, then checks socket-buffer limits and logs
// each warning of checkSocketBufferLimits once.
void prepareTransport(const EnvironmentOptions& options = {});

// The shipped config asks for 4 MB socket buffers with `max` (a wish: Cyclone starts with what
// the kernel allows); a `min` is a hard floor (Cyclone refuses to create a participant below
// it). Against net.core.rmem_max / wmem_max: a `max` above the cap gives a warning naming the
// /proc file, both sizes, the sysctl command and the config element; a `min` above it throws
// Error(kTransport) with the same details. A missing /proc file (non-Linux) is skipped.
std::vector<std::string> checkSocketBufferLimits(const EnvironmentOptions& options);

// An attribute ("min" or "max") of an element of the Cyclone XML, in bytes (0 when absent).
// Throws Error(kConfig) for an unparsable size.
std::uint64_t configuredBufferSize(const std::string& xml_path, const std::string& element,
                                   const std::string& attribute);
// Parses a Cyclone memory size ("4MB", "4 MiB", "65000B", "64kB"); binary multiples.
std::uint64_t parseMemorySize(const std::string& text, const std::string& where);

}  // namespace pls4d::transport
