#include "frame_ledger.hpp"


namespace pls4d::metrics_sink {

void FrameLedger::received(const SequenceId& sequence, FrameIndex frame, Clock::time_point now) {
  Sequence& s = sequences_[sequence];
  last_arrival_ = now;
  if (!s.seen.insert(frame)) return;  // a duplicate counts once
  ++received_;
  s.missing.erase(frame);
  s.lost.erase(frame);
  // Every earlier frame not seen yet is now known to be missing (the first frame is 0).
  const auto before = s.seen.before(frame);
  const FrameIndex from = before ? *before + 1 : 0;
  if (frame == *s.seen.last()) {
    for (FrameIndex f = from; f < frame; ++f)
      if (!s.seen.contains(f) && !s.lost.count(f)) s.missing.emplace(f, now);
  }
}

std::vector<FrameId> FrameLedger::declareLost(Clock::time_point now) {
  std::vector<FrameId> out;
  for (auto& [id, s] : sequences_) {
    for (auto it = s.missing.begin(); it != s.missing.end();) {
      if (now - it->second < lost_after_) {
        ++it;
        continue;
      }
      s.lost.insert(it->first);
      out.push_back({id, it->first});
      it = s.missing.erase(it);
    }
  }
  return out;
}

bool FrameLedger::giveUpTail(std::size_t expected, Clock::time_point now) {
  const std::size_t accounted = received_ + lostCount();
  if (accounted >= expected || received_ == 0 || now - last_arrival_ < lost_after_) return false;
  tail_lost_ += expected - accounted;
  return true;
}

std::vector<FrameIndex> FrameLedger::lost(const SequenceId& sequence) const {
  const auto it = sequences_.find(sequence);
  if (it == sequences_.end()) return {};
  return {it->second.lost.begin(), it->second.lost.end()};
}

std::vector<FrameIndex> FrameLedger::notScored(const SequenceId& sequence) const {
  const auto it = sequences_.find(sequence);
  if (it == sequences_.end()) return {};
  std::set<FrameIndex> all = it->second.lost;
  all.insert(it->second.unscored.begin(), it->second.unscored.end());
  return {all.begin(), all.end()};
}

std::size_t FrameLedger::unscoredCount() const {
  std::size_t n = 0;
  for (const auto& [id, s] : sequences_) n += s.unscored.size();
  return n;
}

std::size_t FrameLedger::lostCount() const {
  std::size_t n = tail_lost_;
  for (const auto& [id, s] : sequences_) n += s.lost.size();
  return n;
}

}  // namespace pls4d::metrics_sink
