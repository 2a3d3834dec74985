#pragma once
#include <cstddef>
#include <optional>
#include <utility>
#include <vector>

#include "pls4d/core/ids.hpp"

namespace pls4d::metrics_sink {

// The frames of a sequence seen so far, as sorted disjoint runs [first, last]: frames arrive in
// order, so a whole sequence is one run, and memory stays flat however long the sink runs (a
// std::set kept one node per frame).
class FrameSet {
 public:
  // Whether `frame` was new.
  bool insert(FrameIndex frame);
  bool contains(FrameIndex frame) const;
  // The largest frame seen below `frame`, if any.
  std::optional<FrameIndex> before(FrameIndex frame) const;
  std::optional<FrameIndex> last() const;
  std::size_t runs() const { return runs_.size(); }

 private:
  std::vector<std::pair<FrameIndex, FrameIndex>> runs_;
};

}  // namespace pls4d::metrics_sink
