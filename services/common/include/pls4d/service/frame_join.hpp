#pragma once
// Pairs two streams by frame (sequence, frame index): a scan's points (pls4d/raw_scan) with its
// pose (pls4d/scan_pose) in the sampler and public_output, and there the scan with its labels
// (pls4d/labelled_scan), which come a few frames later. Either side may come first; each side
// holds at most `capacity` unmatched frames, the oldest dropped (and reported) beyond that, so a
// frame the other side lost never grows the buffers.
#include <cstddef>
#include <map>
#include <optional>
#include <utility>
#include <vector>

#include "pls4d/core/ids.hpp"

namespace pls4d::service {

template <typename First, typename Second>
class FrameJoin {
 public:
  using Key = std::pair<SequenceId, FrameIndex>;
  struct Pair {
    Key key;
    First first;
    Second second;
  };

  explicit FrameJoin(std::size_t capacity) : capacity_(capacity) {}

  std::optional<Pair> addFirst(const Key& key, First value) { return add(key, std::move(value), firsts_, seconds_); }
  std::optional<Pair> addSecond(const Key& key, Second value) {
    auto it = firsts_.find(key);
    if (it == firsts_.end()) {
      hold(seconds_, key, std::move(value));
      return std::nullopt;
    }
    Pair p{key, std::move(it->second), std::move(value)};
    firsts_.erase(it);
    return p;
  }
  // Frames dropped since the last call, unmatched (the oldest beyond capacity).
  std::vector<Key> takeDropped() { return std::exchange(dropped_, {}); }
  std::size_t pending() const { return firsts_.size() + seconds_.size(); }

 private:
  std::optional<Pair> add(const Key& key, First value, std::map<Key, First>& firsts, std::map<Key, Second>& seconds) {
    auto it = seconds.find(key);
    if (it == seconds.end()) {
      hold(firsts, key, std::move(value));
      return std::nullopt;
    }
    Pair p{key, std::move(value), std::move(it->second)};
    seconds.erase(it);
    return p;
  }
  template <typename T>
  void hold(std::map<Key, T>& side, const Key& key, T value) {
    side[key] = std::move(value);
    while (side.size() > capacity_) {
      dropped_.push_back(side.begin()->first);
      side.erase(side.begin());
    }
  }

  std::size_t capacity_;
  std::map<Key, First> firsts_;
  std::map<Key, Second> seconds_;
  std::vector<Key> dropped_;
};

}  // namespace pls4d::service
