#include "pls4d/transport/topic.hpp"

#include <dds/dds.h>

#include "convert.hpp"
#include "message_list.hpp"
#include "pls4d/transport/dds_error.hpp"

namespace pls4d::transport {

template <typename M>
Topic<M>::Topic(const Participant& participant, std::string name)
    : participant_(participant.handle()), name_(std::move(name)) {
  entity_ = Entity(checkDds(
      dds_create_topic(participant_, detail::IdlTraits<M>::descriptor(), name_.c_str(), nullptr, nullptr), name_,
      "dds_create_topic"));
}

#define PLS4D_INSTANTIATE(M) template class Topic<M>;
PLS4D_TRANSPORT_FOR_EACH_MESSAGE(PLS4D_INSTANTIATE)
#undef PLS4D_INSTANTIATE

}  // namespace pls4d::transport
