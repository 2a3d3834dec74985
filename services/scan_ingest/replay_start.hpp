#pragma once
// ReplayStart: where a replay of several sequences begins. A fresh replay starts at the first
// frame of the first sequence; a restarted scan_ingest goes on at the frame its state file names
// last (sent again: a reader that has it skips it), in that frame's sequence, and the sequences
// before it count as sent.
#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "pls4d/core/ids.hpp"

namespace pls4d::scan_ingest {

struct ReplayStart {
  std::size_t sequence = 0;  // index into the replayed sequences
  FrameIndex frame = 0;      // first frame of that sequence to send
  bool resend = false;       // that frame was sent before the restart
};

// `sequences`: (id, frames) of each replayed sequence, in replay order. `last`: the last frame
// the state file logged (sequence id, frame), if any. A logged frame of a sequence that is not
// replayed, or past its end, starts the replay afresh.
ReplayStart replayStart(const std::vector<std::pair<SequenceId, std::size_t>>& sequences,
                        const std::optional<std::pair<SequenceId, FrameIndex>>& last);

}  // namespace pls4d::scan_ingest
