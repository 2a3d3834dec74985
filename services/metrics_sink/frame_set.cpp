#include "frame_set.hpp"

#include <algorithm>

namespace pls4d::metrics_sink {
namespace {

// The first run whose last frame is >= f (the run that holds f, or the next one).
template <class Runs>
auto runAtOrAfter(Runs& runs, FrameIndex f) {
  return std::lower_bound(runs.begin(), runs.end(), f, [](const auto& run, FrameIndex x) { return run.second < x; });
}

}  // namespace

bool FrameSet::insert(FrameIndex frame) {
  auto it = runAtOrAfter(runs_, frame);
  if (it != runs_.end() && it->first <= frame) return false;
  const bool joins_prev = it != runs_.begin() && std::prev(it)->second + 1 == frame;
  const bool joins_next = it != runs_.end() && it->first == frame + 1;
  if (joins_prev && joins_next) {
    std::prev(it)->second = it->second;
    runs_.erase(it);
  } else if (joins_prev) {
    std::prev(it)->second = frame;
  } else if (joins_next) {
    it->first = frame;
  } else {
    runs_.insert(it, {frame, frame});
  }
  return true;
}

bool FrameSet::contains(FrameIndex frame) const {
  const auto it = runAtOrAfter(runs_, frame);
  return it != runs_.end() && it->first <= frame;
}

std::optional<FrameIndex> FrameSet::before(FrameIndex frame) const {
  if (frame == 0) return std::nullopt;
  auto it = runAtOrAfter(runs_, frame - 1);
  if (it != runs_.end() && it->first <= frame - 1) return frame - 1;
  if (it == runs_.begin()) return std::nullopt;
  return std::prev(it)->second;
}

std::optional<FrameIndex> FrameSet::last() const {
  if (runs_.empty()) return std::nullopt;
  return runs_.back().second;
}

}  // namespace pls4d::metrics_sink
