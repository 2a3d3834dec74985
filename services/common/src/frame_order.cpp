#include "pls4d/service/frame_order.hpp"

#include <algorithm>

#include <spdlog/spdlog.h>

namespace pls4d::service {

FrameOrder::FrameOrder(std::chrono::milliseconds gap_timeout, std::optional<LoggedFrame> last)
    : gap_timeout_(gap_timeout), last_(std::move(last)) {}

bool FrameOrder::isLate(const LoggedFrame& f) const {
  return last_ && f.sequence == last_->sequence && f.frame <= last_->frame && f.stamp_ns <= last_->stamp_ns;
}

FrameIndex FrameOrder::expected(const LoggedFrame& f) const {
  // Another sequence, or this one with an earlier frame number and a newer stamp (replayed
  // again): a new stream, which starts at frame 0 unless the replay started later.
  if (!last_ || f.sequence != last_->sequence || f.frame <= last_->frame) return 0;
  return last_->frame + 1;
}

FrameTurn FrameOrder::turn(const LoggedFrame& f, Clock::duration waited, const std::vector<FrameIndex>* window) const {
  if (isLate(f)) return FrameTurn::kLate;
  const FrameIndex first = expected(f);
  if (f.frame <= first) return FrameTurn::kNow;
  // Frames first .. f-1 are missing. A window that names none of them says they never went
  // down the chain (lost upstream, or a replay that started later): nothing to wait for.
  if (window != nullptr && !window->empty() &&
      std::none_of(window->begin(), window->end(), [&](FrameIndex w) { return w >= first && w < f.frame; })) {
    return FrameTurn::kNow;
  }
  return waited < gap_timeout_ ? FrameTurn::kWait : FrameTurn::kNow;
}

void FrameOrder::passed(const LoggedFrame& f) {
  if (!isLate(f)) last_ = f;
}

void FrameOrder::reportWait(const LoggedFrame& f) {
  if (wait_reported_ == f) return;
  spdlog::info("frame {}: waiting up to {} ms for frame(s) {}-{} before it", f.frame, gap_timeout_.count(), expected(f),
               f.frame - 1);
  wait_reported_ = f;
}

}  // namespace pls4d::service
