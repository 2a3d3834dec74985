#include "pls4d/service/frame_order.hpp"

#include <spdlog/spdlog.h>

namespace pls4d::service {

FrameOrder::FrameOrder(std::chrono::milliseconds gap_timeout, std::optional<LoggedFrame> last)
    : gap_timeout_(gap_timeout), last_(std::move(last)) {}

bool FrameOrder::isLate(const LoggedFrame& f) const {
  return last_ && f.sequence == last_->sequence && f.frame <= last_->frame && f.stamp_ns <= last_->stamp_ns;
}

FrameTurn FrameOrder::turn(const LoggedFrame& f, Clock::duration waited) const {
  if (!last_ || f.sequence != last_->sequence) return FrameTurn::kNow;
  if (isLate(f)) return FrameTurn::kLate;
  // An earlier frame number with a newer stamp: the sequence replayed again from the start.
  if (f.frame <= last_->frame || f.frame == last_->frame + 1) return FrameTurn::kNow;
  return waited < gap_timeout_ ? FrameTurn::kWait : FrameTurn::kNow;
}

void FrameOrder::passed(const LoggedFrame& f) {
  if (!isLate(f)) last_ = f;
}

void FrameOrder::reportWait(const LoggedFrame& f) {
  if (wait_reported_ == f || !last_) return;
  spdlog::info("frame {}: waiting up to {} ms for frame(s) {}-{} before it", f.frame, gap_timeout_.count(),
               last_->frame + 1, f.frame - 1);
  wait_reported_ = f;
}

}  // namespace pls4d::service
