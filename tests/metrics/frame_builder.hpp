#pragma once
// Builds ground-truth / prediction label arrays point block by point block, for tests whose
// expected values are computed by hand from the definitions.
#include <cstdint>
#include <vector>

#include "pls4d/core/ids.hpp"

namespace pls4d::metrics::testing {

// Raw SemanticKITTI ids used in the tests (learning class in brackets).
constexpr std::uint32_t kCar = 10;           // [1] thing
constexpr std::uint32_t kTruck = 18;         // [4] thing
constexpr std::uint32_t kOtherVehicle = 20;  // [5] thing
constexpr std::uint32_t kPerson = 30;        // [6] thing
constexpr std::uint32_t kRoad = 40;          // [9] stuff
constexpr std::uint32_t kBuilding = 50;      // [13] stuff
constexpr std::uint32_t kUnlabelled = 0;     // [0] ignored

struct FrameBuilder {
  std::vector<std::uint32_t> gt, pred;
  // n points labelled (gt_sem, gt_id) in the ground truth and (pred_sem, pred_id) predicted.
  FrameBuilder& add(int n, std::uint32_t gt_sem, std::uint32_t gt_id, std::uint32_t pred_sem, std::uint32_t pred_id) {
    for (int i = 0; i < n; ++i) {
      gt.push_back(encodeLabel(gt_sem, gt_id));
      pred.push_back(encodeLabel(pred_sem, pred_id));
    }
    return *this;
  }
  // n points predicted exactly as the ground truth.
  FrameBuilder& same(int n, std::uint32_t sem, std::uint32_t id) { return add(n, sem, id, sem, id); }
};

}  // namespace pls4d::metrics::testing
