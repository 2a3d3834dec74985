#pragma once
// The one place where C++ messages (messages.hpp) meet the idlc-generated C types.
// toIdl borrows the message's vectors (sequences with _release = false), so publishing copies
// the data once, straight into the serialised sample; fromIdl copies out of a loaned sample.
#include <array>
#include <string>
#include <vector>

#include "pls4d.h"
#include "pls4d/transport/messages.hpp"

namespace pls4d::transport::detail {

// Storage a borrowed IDL sample needs beyond the message itself.
struct Scratch {
  std::vector<pls4d_msg_StageStamp> trace;
  std::vector<std::array<char, 33>> names;
};

template <typename M>
struct IdlTraits;

#define PLS4D_IDL_TRAITS(M)                                                      \
  template <>                                                                    \
  struct IdlTraits<M> {                                                          \
    using Idl = pls4d_msg_##M;                                                   \
    static const dds_topic_descriptor_t* descriptor() { return &pls4d_msg_##M##_desc; } \
  };                                                                             \
  void toIdl(const M& m, pls4d_msg_##M& out, Scratch& scratch);                 \
  void fromIdl(const pls4d_msg_##M& in, M& out, const std::string& where);

PLS4D_IDL_TRAITS(RawScan)
PLS4D_IDL_TRAITS(AlignedScan)
PLS4D_IDL_TRAITS(GroundTruthLabels)
PLS4D_IDL_TRAITS(Volume4D)
PLS4D_IDL_TRAITS(NetworkOutput)
PLS4D_IDL_TRAITS(LabelledScan)
PLS4D_IDL_TRAITS(MetricsReport)
PLS4D_IDL_TRAITS(StageTiming)
#undef PLS4D_IDL_TRAITS

// The schema version of a sample without converting it (every message embeds a Header).
template <typename Idl>
std::uint32_t schemaVersionOf(const Idl& sample) {
  return sample.header.schema_version;
}

}  // namespace pls4d::transport::detail
