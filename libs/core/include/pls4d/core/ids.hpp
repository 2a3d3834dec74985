#pragma once
#include <cstdint>
#include <string>

namespace pls4d {

// A sequence is named as in SemanticKITTI ("08"); a sensor stream carries the same name.
using SequenceId = std::string;
// Index of a scan within its sequence (the NNNNNN of its file name).
using FrameIndex = std::uint32_t;

struct FrameId {
  SequenceId sequence;
  FrameIndex frame = 0;
  bool operator==(const FrameId& o) const { return sequence == o.sequence && frame == o.frame; }
};

// SemanticKITTI point labels: raw semantic id in the low 16 bits, instance id in the high 16.
inline std::uint32_t semanticOf(std::uint32_t label) { return label & 0xFFFFu; }
inline std::uint32_t instanceOf(std::uint32_t label) { return label >> 16; }
inline std::uint32_t encodeLabel(std::uint32_t semantic, std::uint32_t instance) {
  return (instance << 16) | (semantic & 0xFFFFu);
}

}  // namespace pls4d
