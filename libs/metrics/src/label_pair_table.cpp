#include "pls4d/metrics/label_pair_table.hpp"

#include <algorithm>

namespace pls4d::metrics {
namespace {

// Hand-written open addressing (linear probing, Fibonacci hashing): a frame has a few hundred
// distinct pairs, so the table stays in L1/L2 and one probe per point beats std::unordered_map
// by ~10x (README, Performance).
inline std::size_t slotOf(std::uint64_t key, int bits) {
  return static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ull) >> (64 - bits));
}

}  // namespace

LabelPairTable::LabelPairTable() {
  bits_ = 12;
  keys_.assign(std::size_t{1} << bits_, kEmpty);
  counts_.assign(keys_.size(), 0);
}

void LabelPairTable::grow() {
  std::vector<std::uint64_t> old_keys;
  std::vector<std::uint32_t> old_counts;
  old_keys.swap(keys_);
  old_counts.swap(counts_);
  ++bits_;
  keys_.assign(std::size_t{1} << bits_, kEmpty);
  counts_.assign(keys_.size(), 0);
  used_.clear();
  const std::size_t mask = keys_.size() - 1;
  for (std::size_t i = 0; i < old_keys.size(); ++i) {
    if (old_keys[i] == kEmpty) continue;
    std::size_t s = slotOf(old_keys[i], bits_);
    while (keys_[s] != kEmpty) s = (s + 1) & mask;
    keys_[s] = old_keys[i];
    counts_[s] = old_counts[i];
    used_.push_back(static_cast<std::uint32_t>(s));
  }
}

void LabelPairTable::build(const std::uint32_t* gt, const std::uint32_t* pred, std::size_t n) {
  for (std::uint32_t s : used_) {
    keys_[s] = kEmpty;
    counts_[s] = 0;
  }
  used_.clear();
  sentinel_count_ = 0;

  std::uint64_t last = kEmpty;
  std::uint32_t* last_count = &sentinel_count_;
  std::size_t mask = keys_.size() - 1;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint64_t key = (static_cast<std::uint64_t>(gt[i]) << 32) | pred[i];
    // Neighbouring points of a scan mostly share their labels: one compare instead of a probe.
    if (key == last) {
      ++*last_count;
      continue;
    }
    last = key;
    if (key == kEmpty) {
      last_count = &sentinel_count_;
      ++*last_count;
      continue;
    }
    std::size_t s = slotOf(key, bits_);
    while (keys_[s] != key && keys_[s] != kEmpty) s = (s + 1) & mask;
    if (keys_[s] == kEmpty) {
      if (2 * (used_.size() + 1) > keys_.size()) {  // keep the load under one half
        grow();
        mask = keys_.size() - 1;
        s = slotOf(key, bits_);
        while (keys_[s] != kEmpty) s = (s + 1) & mask;
      }
      keys_[s] = key;
      used_.push_back(static_cast<std::uint32_t>(s));
    }
    last_count = &counts_[s];
    ++*last_count;
  }

  pairs_.clear();
  pairs_.reserve(used_.size() + 1);
  for (std::uint32_t s : used_) {
    LabelPair p;
    p.gt = static_cast<std::uint32_t>(keys_[s] >> 32);
    p.pred = static_cast<std::uint32_t>(keys_[s]);
    p.count = counts_[s];
    pairs_.push_back(p);
  }
  if (sentinel_count_ > 0) pairs_.push_back(LabelPair{0xFFFFFFFFu, 0xFFFFFFFFu, sentinel_count_, 0, 0});
  std::sort(pairs_.begin(), pairs_.end(), [](const LabelPair& a, const LabelPair& b) {
    return a.gt != b.gt ? a.gt < b.gt : a.pred < b.pred;
  });
}

std::pair<long, long> LabelPairTable::classify(const std::vector<std::uint8_t>& lut, std::uint8_t unknown) {
  long bad_gt = -1, bad_pred = -1;
  for (std::size_t i = 0; i < pairs_.size(); ++i) {
    LabelPair& p = pairs_[i];
    p.gt_class = lut[p.gt & 0xFFFFu];
    p.pred_class = lut[p.pred & 0xFFFFu];
    if (p.gt_class == unknown && bad_gt < 0) bad_gt = static_cast<long>(i);
    if (p.pred_class == unknown && bad_pred < 0) bad_pred = static_cast<long>(i);
  }
  return {bad_gt, bad_pred};
}

}  // namespace pls4d::metrics
