#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

namespace pls4d::metrics {

// How often each (ground-truth label, predicted label) pair occurs in one frame, with both
// labels mapped to learning classes. Every metric here is a function of this table, so the
// points are touched once per frame and memory is bounded by the number of segments.
struct LabelPair {
  std::uint32_t gt = 0;    // raw 32-bit SemanticKITTI label
  std::uint32_t pred = 0;  // raw 32-bit label
  std::uint32_t count = 0;
  std::uint8_t gt_class = 0;    // learning class of gt & 0xFFFF
  std::uint8_t pred_class = 0;  // learning class of pred & 0xFFFF
  std::uint32_t gtInstance() const { return gt >> 16; }
  std::uint32_t predInstance() const { return pred >> 16; }
};

class LabelPairTable {
 public:
  LabelPairTable();
  // Counts the pairs of one frame; pairs() is then sorted by (gt, pred). Classes are 0 until
  // classify() runs.
  void build(const std::uint32_t* gt, const std::uint32_t* pred, std::size_t n);
  // Fills the learning classes from a 65536-entry LUT (raw id -> class). Returns the index of
  // the first pair whose gt (first) or pred (second) raw id maps to `unknown`, or -1 each.
  std::pair<long, long> classify(const std::vector<std::uint8_t>& lut, std::uint8_t unknown);
  const std::vector<LabelPair>& pairs() const { return pairs_; }

 private:
  void grow();
  static constexpr std::uint64_t kEmpty = ~0ull;
  std::vector<std::uint64_t> keys_;
  std::vector<std::uint32_t> counts_;
  std::vector<std::uint32_t> used_;  // occupied slots, to clear and list them quickly
  std::uint32_t sentinel_count_ = 0;  // the pair whose key equals kEmpty (0xFFFFFFFF twice)
  int bits_ = 0;
  std::vector<LabelPair> pairs_;
};

}  // namespace pls4d::metrics
