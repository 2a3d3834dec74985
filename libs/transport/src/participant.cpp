#include "pls4d/transport/participant.hpp"

#include <dds/dds.h>

#include "pls4d/transport/dds_error.hpp"

namespace pls4d::transport {

Participant::Participant(std::uint32_t domain)
    : entity_(checkDds(dds_create_participant(domain, nullptr, nullptr), "domain " + std::to_string(domain),
                       "dds_create_participant (check CYCLONEDDS_URI and net.core.rmem_max)")) {}

}  // namespace pls4d::transport
