#pragma once
#include <algorithm>
#include <chrono>
#include <deque>
#include <utility>

namespace pls4d::pipeline {

// A FIFO of work items where only the head waits: an item's wait starts when it reaches the
// head, so a burst queued behind one slow item does not time out for the time it spent queued
// (the sampler's feedback wait, the oracle's wait for ground truth).
template <class T>
class HeadOfLineQueue {
 public:
  using Clock = std::chrono::steady_clock;

  void push(T item, Clock::time_point now) { items_.emplace_back(std::move(item), now); }
  // Queues `item` before the first item `q` with before(item, q), e.g. a frame that arrived after
  // a later one goes back to its place. Put at the head, its wait starts now; the head it displaced
  // starts waiting again when it is the head once more.
  template <class Before>
  void insert(T item, Clock::time_point now, Before before) {
    auto at = std::find_if(items_.begin(), items_.end(), [&](const auto& q) { return before(item, q.first); });
    items_.emplace(at, std::move(item), now);
  }
  bool empty() const { return items_.empty(); }
  std::size_t size() const { return items_.size(); }
  T& front() { return items_.front().first; }
  // How long the head has waited at the head.
  Clock::duration waited(Clock::time_point now) const { return now - items_.front().second; }
  // Removes the head; the next one's wait starts now.
  void pop(Clock::time_point now) {
    items_.pop_front();
    if (!items_.empty() && items_.front().second < now) items_.front().second = now;
  }

 private:
  std::deque<std::pair<T, Clock::time_point>> items_;
};

}  // namespace pls4d::pipeline
