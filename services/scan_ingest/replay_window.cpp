#include "replay_window.hpp"

#include <algorithm>

namespace pls4d::scan_ingest {

ReplayWindow::ReplayWindow(std::size_t max_in_flight, std::chrono::milliseconds max_wait, FrameIndex first)
    : max_in_flight_(max_in_flight), max_wait_(max_wait), first_(first) {}

bool ReplayWindow::allows(FrameIndex next, const TrackerProgress& progress, Clock::time_point now) {
  tracker_seen_ = tracker_seen_ || progress.alive;
  if (max_in_flight_ == 0 || !tracker_seen_) {
    held_since_.reset();
    return true;
  }
  if (progress.alive && progress.finished && (!finished_ || *progress.finished > *finished_)) {
    finished_ = progress.finished;
    held_since_.reset();  // progress: the wait starts again
  }
  // Frames before `next` not yet finished (frames up to the newest finished one count as done,
  // also those the chain dropped or skipped).
  const std::size_t done = std::max<std::size_t>(first_, finished_ ? static_cast<std::size_t>(*finished_) + 1 : 0);
  const std::size_t in_flight = next > done ? next - done : 0;
  if (in_flight < max_in_flight_) {
    held_since_.reset();
    return true;
  }
  if (!held_since_) held_since_ = now;
  if (now - *held_since_ >= max_wait_) {
    ++forced_;
    held_since_.reset();
    return true;
  }
  return false;
}

}  // namespace pls4d::scan_ingest
