#include "replay_start.hpp"

namespace pls4d::scan_ingest {

ReplayStart replayStart(const std::vector<std::pair<SequenceId, std::size_t>>& sequences,
                        const std::optional<std::pair<SequenceId, FrameIndex>>& last) {
  if (!last) return {};
  for (std::size_t q = 0; q < sequences.size(); ++q) {
    if (sequences[q].first == last->first && last->second < sequences[q].second) return {q, last->second, true};
  }
  return {};
}

}  // namespace pls4d::scan_ingest
