#include "pls4d/transport/participant.hpp"

#include <dds/dds.h>

#include <cstdlib>
#include <string>

#include "pls4d/transport/dds_error.hpp"

namespace pls4d::transport {
namespace {

// Cyclone prints why it refused (a bad XML element, a certificate or a security document whose
// signature fails) on stderr just before; this names what to look at.
std::string participantHint() {
  const char* uri = std::getenv("CYCLONEDDS_URI");
  return std::string("dds_create_participant (CYCLONEDDS_URI=") + (uri != nullptr ? uri : "(unset)") +
         ": Cyclone's reason is logged just above; check that configuration and, with DDS Security, the "
         "certificates, governance and permissions it names (scripts/security check); or net.core.rmem_max)";
}

}  // namespace

Participant::Participant(std::uint32_t domain)
    : entity_(checkDds(dds_create_participant(domain, nullptr, nullptr), "domain " + std::to_string(domain),
                       participantHint())) {}

}  // namespace pls4d::transport
