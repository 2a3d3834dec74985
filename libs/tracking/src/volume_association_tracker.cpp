#include "volume_association_tracker.hpp"

#include <algorithm>
#include <limits>

#include <Eigen/Core>

#include "pls4d/tracking/hungarian.hpp"

namespace pls4d::tracking {

VolumeAssociationTracker::VolumeAssociationTracker(const TrackerOptions& options, const LabelConfig& labels)
    : options_(options), raw_lut_(detail::rawLut(labels)) {
  validate(options_, "TrackerOptions");
}

void VolumeAssociationTracker::reset() {
  memory_.clear();
  misses_.clear();
  guard_.clear();
}

TrackResult VolumeAssociationTracker::track(const TrackerInput& in) {
  detail::validateInput(in, false);
  if (guard_.startsNewSequence(in)) {
    memory_.clear();
    misses_.clear();
  }
  const std::size_t n = in.num_points;
  const auto& ao = options_.association;

  std::uint32_t num_local = 0;
  for (std::size_t i = 0; i < n; ++i) num_local = std::max(num_local, in.instance[i]);
  const std::size_t cols = static_cast<std::size_t>(num_local) + 1;  // column 0: no current instance

  // Pass 1: points the memory holds. Rows: remembered alive tracks (row 0: none / stuff).
  std::unordered_map<std::uint32_t, std::uint32_t> row_of;  // track id -> row
  std::vector<std::uint32_t> track_of_row{0};
  std::vector<std::pair<std::uint32_t, std::uint32_t>> shared;  // (row, local) per shared point
  shared.reserve(n / 2);
  const std::vector<std::uint32_t>* labels = nullptr;
  FrameIndex cached = 0;
  bool have_cache = false;
  FrameIndex oldest = in.current_frame;
  for (std::size_t i = 0; i < n; ++i) {
    const FrameIndex f = in.source_frame[i];
    oldest = std::min(oldest, f);
    if (!have_cache || f != cached) {
      auto it = memory_.find(f);
      labels = it == memory_.end() ? nullptr : &it->second;
      cached = f;
      have_cache = true;
    }
    if (labels == nullptr || in.source_index[i] >= labels->size()) continue;
    std::uint32_t prev = (*labels)[in.source_index[i]];
    if (prev == kAbsent) continue;
    if (prev != 0 && !misses_.count(prev)) prev = 0;  // ended tracks are never revived
    std::uint32_t row = 0;
    if (prev != 0) {
      auto [it, inserted] = row_of.emplace(prev, static_cast<std::uint32_t>(track_of_row.size()));
      if (inserted) track_of_row.push_back(prev);
      row = it->second;
    }
    shared.emplace_back(row, in.instance[i]);
  }

  // Intersections and sizes on the shared points.
  const std::size_t rows = track_of_row.size();
  Eigen::MatrixXi inter = Eigen::MatrixXi::Zero(static_cast<Eigen::Index>(rows), static_cast<Eigen::Index>(cols));
  for (const auto& [r, c] : shared) ++inter(r, c);
  const Eigen::VectorXi prev_size = inter.rowwise().sum();
  const Eigen::RowVectorXi cur_size = inter.colwise().sum();

  std::vector<Eigen::Index> rr, cc;  // eligible rows / columns
  for (Eigen::Index r = 1; r < static_cast<Eigen::Index>(rows); ++r)
    if (prev_size(r) > ao.min_previous_points) rr.push_back(r);
  for (Eigen::Index c = 1; c < static_cast<Eigen::Index>(cols); ++c)
    if (cur_size(c) > ao.min_current_points) cc.push_back(c);

  std::vector<std::uint32_t> track_of_local(cols, 0);
  std::vector<char> matched_local(cols, 0);
  if (!rr.empty() && !cc.empty()) {
    Eigen::MatrixXd iou(static_cast<Eigen::Index>(rr.size()), static_cast<Eigen::Index>(cc.size()));
    for (std::size_t a = 0; a < rr.size(); ++a)
      for (std::size_t b = 0; b < cc.size(); ++b) {
        const double i_ab = inter(rr[a], cc[b]);
        iou(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b)) = i_ab / (prev_size(rr[a]) + cur_size(cc[b]) - i_ab);
      }
    // Maximise total IoU over allowed pairs; a disallowed pair costs 0, i.e. gains nothing.
    const Eigen::MatrixXd cost = -(iou.array() > ao.min_iou).select(iou, 0.0);
    const std::vector<int> match = solveAssignment(cost);
    for (std::size_t a = 0; a < rr.size(); ++a) {
      if (match[a] < 0) continue;
      const auto b = static_cast<std::size_t>(match[a]);
      if (!(iou(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b)) > ao.min_iou)) continue;
      const auto c = static_cast<std::size_t>(cc[b]);
      const std::uint32_t id = track_of_row[static_cast<std::size_t>(rr[a])];
      track_of_local[c] = id;
      matched_local[c] = 1;
    }
  }

  // Ages: matched tracks restart, the others grow and end past max_age.
  for (auto it = misses_.begin(); it != misses_.end();) {
    ++it->second;
    it = it->second > ao.max_age ? misses_.erase(it) : std::next(it);
  }
  for (std::size_t c = 1; c < cols; ++c)
    if (matched_local[c]) misses_[track_of_local[c]] = 0;

  // New tracks for unmatched instances big enough ever to be written out (saves 16-bit ids).
  std::vector<int> volume_size(cols, 0);
  for (std::size_t i = 0; i < n; ++i) ++volume_size[in.instance[i]];
  TrackResult result;
  for (std::size_t c = 1; c < cols; ++c) {
    if (!matched_local[c] && volume_size[c] > 0 && volume_size[c] >= options_.min_output_points) {
      track_of_local[c] = ids_.next([this](std::uint32_t id) { return misses_.count(id) > 0; });
      misses_[track_of_local[c]] = 0;
    }
    if (track_of_local[c] != 0) result.assignment.emplace_back(static_cast<std::uint32_t>(c), track_of_local[c]);
  }

  // Per-point ids, then remember them for the next volume; scans older than this volume's
  // oldest can never be shared again.
  result.track_id.resize(n);
  for (std::size_t i = 0; i < n; ++i) result.track_id[i] = track_of_local[in.instance[i]];
  std::vector<std::uint32_t>* slot = nullptr;
  have_cache = false;
  for (std::size_t i = 0; i < n; ++i) {
    const FrameIndex f = in.source_frame[i];
    if (!have_cache || f != cached) {
      slot = &memory_[f];
      cached = f;
      have_cache = true;
    }
    const std::uint32_t idx = in.source_index[i];
    if (idx >= slot->size()) slot->resize(std::max<std::size_t>(idx + 1, slot->size() * 3 / 2), kAbsent);
    (*slot)[idx] = result.track_id[i];
  }
  memory_.erase(memory_.begin(), memory_.lower_bound(oldest));

  detail::writeLabels(in, raw_lut_, options_.min_output_points, result);
  return result;
}

}  // namespace pls4d::tracking
