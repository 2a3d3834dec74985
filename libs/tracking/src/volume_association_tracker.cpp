#include "volume_association_tracker.hpp"

#include <algorithm>
#include <limits>

#include <Eigen/Core>

#include "pls4d/tracking/hungarian.hpp"

namespace pls4d::tracking {

VolumeAssociationTracker::VolumeAssociationTracker(const TrackerOptions& options, const LabelConfig& labels)
    : options_(options), raw_lut_(detail::rawLut(labels)), ids_(static_cast<std::uint32_t>(options.first_track_id)) {
  validate(options_, "TrackerOptions");
}

TrackResult VolumeAssociationTracker::track(const TrackerInput& in) {
  detail::validateInput(in, false);
  if (guard_.startsNewSequence(in)) {
    memory_.clear();
    misses_.clear();
    centroid_.clear();
  }
  const std::size_t n = in.num_points;
  const auto& ao = options_.association;

  std::uint32_t num_local = 0;
  for (std::size_t i = 0; i < n; ++i) num_local = std::max(num_local, in.instance[i]);
  const std::size_t cols = static_cast<std::size_t>(num_local) + 1;  // column 0: no current instance

  // Pass 1: points the memory holds. Rows: remembered alive tracks (row 0: none / stuff).
  // Dense id -> row table (ids are 16-bit) instead of a hash map: this loop sees every point.
  if (row_of_id_.empty()) row_of_id_.assign(0x10000, -1);
  // Likewise a dense alive flag per id: a hash lookup per remembered point was a third of the
  // association's time (measured).
  if (alive_.empty()) alive_.assign(0x10000, 0);
  for (const auto& kv : misses_) alive_[kv.first & 0xFFFFu] = 1;
  std::vector<std::uint32_t> track_of_row{0};
  // Intersections counted straight into a (alive tracks + 1) x (local instances + 1) matrix.
  Eigen::MatrixXi inter = Eigen::MatrixXi::Zero(static_cast<Eigen::Index>(misses_.size() + 1), static_cast<Eigen::Index>(cols));
  std::vector<std::pair<FrameIndex, std::uint32_t>> max_index;  // per scan in the volume
  const std::vector<std::uint32_t>* labels = nullptr;
  std::size_t cached = 0;
  FrameIndex oldest = in.current_frame;
  std::vector<int> volume_size(cols, 0);  // counted here to spare a pass over the points
  for (std::size_t i = 0; i < n; ++i) {
    ++volume_size[in.instance[i]];
    const FrameIndex f = in.source_frame[i];
    if (max_index.empty() || max_index[cached].first != f) {
      cached = static_cast<std::size_t>(std::find_if(max_index.begin(), max_index.end(), [f](const auto& m) { return m.first == f; }) -
                                        max_index.begin());
      if (cached == max_index.size()) max_index.emplace_back(f, 0);
      auto it = memory_.find(f);
      labels = it == memory_.end() ? nullptr : &it->second;
      oldest = std::min(oldest, f);
    }
    const std::uint32_t idx = in.source_index[i];
    max_index[cached].second = std::max(max_index[cached].second, idx);
    if (labels == nullptr || idx >= labels->size()) continue;
    std::uint32_t prev = (*labels)[idx];
    if (prev == kAbsent) continue;
    if (prev > 0xFFFFu || !alive_[prev]) prev = 0;  // ended tracks are never revived
    std::uint32_t row = 0;
    if (prev != 0) {
      std::int32_t& r = row_of_id_[prev];
      if (r < 0) {
        r = static_cast<std::int32_t>(track_of_row.size());
        track_of_row.push_back(prev);
      }
      row = static_cast<std::uint32_t>(r);
    }
    ++inter(row, in.instance[i]);
  }
  for (std::size_t r = 1; r < track_of_row.size(); ++r) row_of_id_[track_of_row[r]] = -1;
  for (const auto& kv : misses_) alive_[kv.first & 0xFFFFu] = 0;

  // Sizes on the shared points.
  const std::size_t rows = track_of_row.size();
  inter.conservativeResize(static_cast<Eigen::Index>(rows), Eigen::NoChange);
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

  // Centroids of the instances' current-scan points (all their points when none is current).
  std::vector<Eigen::Vector3d> centre;
  if (ao.centroid_gate_m > 0.0 && in.xyz != nullptr) {
    centre.assign(cols, Eigen::Vector3d::Zero());
    std::vector<int> current(cols, 0);
    std::vector<Eigen::Vector3d> all(cols, Eigen::Vector3d::Zero());
    for (std::size_t i = 0; i < n; ++i) {
      const auto c = in.instance[i];
      if (c == 0) continue;
      const Eigen::Vector3d p(in.xyz[3 * i], in.xyz[3 * i + 1], in.xyz[3 * i + 2]);
      all[c] += p;
      if (in.source_frame[i] == in.current_frame) {
        centre[c] += p;
        ++current[c];
      }
    }
    for (std::size_t c = 1; c < cols; ++c)
      centre[c] = current[c] > 0 ? Eigen::Vector3d(centre[c] / current[c])
                                 : Eigen::Vector3d(all[c] / std::max(volume_size[c], 1));
    matchByCentroid(centre, volume_size, track_of_local, matched_local);
  }

  // Ages: matched tracks restart, the others grow and end past max_age.
  for (auto it = misses_.begin(); it != misses_.end();) {
    ++it->second;
    if (it->second > ao.max_age) {
      centroid_.erase(it->first);
      it = misses_.erase(it);
    } else {
      ++it;
    }
  }
  for (std::size_t c = 1; c < cols; ++c)
    if (matched_local[c]) misses_[track_of_local[c]] = 0;

  // New tracks for unmatched instances big enough ever to be written out (saves 16-bit ids).
  TrackResult result;
  for (std::size_t c = 1; c < cols; ++c) {
    if (!matched_local[c] && volume_size[c] > 0 && volume_size[c] >= options_.min_output_points) {
      track_of_local[c] = ids_.next([this](std::uint32_t id) { return misses_.count(id) > 0; });
      misses_[track_of_local[c]] = 0;
    }
    if (track_of_local[c] != 0) {
      result.assignment.emplace_back(static_cast<std::uint32_t>(c), track_of_local[c]);
      if (!centre.empty()) centroid_[track_of_local[c]] = centre[c];
    }
  }

  // Per-point ids, then remember them for the next volume; scans older than this volume's
  // oldest can never be shared again.
  result.track_id.resize(n);
  for (std::size_t i = 0; i < n; ++i) result.track_id[i] = track_of_local[in.instance[i]];
  for (const auto& [f, max_idx] : max_index) {
    auto& slot = memory_[f];
    if (slot.size() <= max_idx) slot.resize(static_cast<std::size_t>(max_idx) + 1, kAbsent);
  }
  std::vector<std::uint32_t>* slot = nullptr;
  FrameIndex slot_frame = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const FrameIndex f = in.source_frame[i];
    if (slot == nullptr || f != slot_frame) {
      slot = &memory_[f];
      slot_frame = f;
    }
    (*slot)[in.source_index[i]] = result.track_id[i];
  }
  memory_.erase(memory_.begin(), memory_.lower_bound(oldest));

  detail::writeLabels(in, raw_lut_, options_.min_output_points, result);
  return result;
}

void VolumeAssociationTracker::matchByCentroid(const std::vector<Eigen::Vector3d>& centre,
                                               const std::vector<int>& volume_size,
                                               std::vector<std::uint32_t>& track_of_local,
                                               std::vector<char>& matched_local) const {
  // Tracks overlap did not match this step, instances it left without one that are big enough
  // ever to be written out (the ones that would start new tracks).
  std::vector<std::uint32_t> taken, tracks;  // a few dozen ids: sorted vectors, no id table
  for (std::size_t c = 1; c < track_of_local.size(); ++c)
    if (matched_local[c]) taken.push_back(track_of_local[c]);
  std::sort(taken.begin(), taken.end());
  for (const auto& [id, m] : misses_)
    if (centroid_.count(id) && !std::binary_search(taken.begin(), taken.end(), id)) tracks.push_back(id);
  std::sort(tracks.begin(), tracks.end());  // the same assignment whatever the hash order
  std::vector<std::size_t> locals;
  for (std::size_t c = 1; c < track_of_local.size(); ++c)
    if (!matched_local[c] && volume_size[c] >= std::max(options_.min_output_points, 1)) locals.push_back(c);
  if (tracks.empty() || locals.empty()) return;
  const double gate = options_.association.centroid_gate_m;
  // Cost distance - gate: negative inside the gate, nearer is cheaper; a pair outside costs 0,
  // which gains nothing (filtered below).
  Eigen::MatrixXd cost(static_cast<Eigen::Index>(tracks.size()), static_cast<Eigen::Index>(locals.size()));
  for (std::size_t a = 0; a < tracks.size(); ++a)
    for (std::size_t b = 0; b < locals.size(); ++b) {
      const double d = (centroid_.at(tracks[a]) - centre[locals[b]]).norm();
      cost(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b)) = std::min(d - gate, 0.0);
    }
  const std::vector<int> match = solveAssignment(cost);
  for (std::size_t a = 0; a < tracks.size(); ++a) {
    if (match[a] < 0) continue;
    const auto b = static_cast<std::size_t>(match[a]);
    if (!(cost(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b)) < 0.0)) continue;
    track_of_local[locals[b]] = tracks[a];
    matched_local[locals[b]] = 1;
  }
}

namespace {
constexpr std::uint32_t kVolumeStateTag = 0x504C5641;  // "PLVA": before the centroids
constexpr std::uint32_t kVolumeStateTag2 = 0x504C5632;  // "PLV2"
}  // namespace

std::string VolumeAssociationTracker::saveState() const {
  detail::StateWriter w;
  w.put(kVolumeStateTag2);
  ids_.save(w);
  guard_.save(w);
  w.put<std::uint64_t>(memory_.size());
  for (const auto& [frame, ids] : memory_) {
    w.put(frame);
    w.put(ids);
  }
  // Sorted, so that the same tracks always give the same bytes.
  std::vector<std::pair<std::uint32_t, int>> misses(misses_.begin(), misses_.end());
  std::sort(misses.begin(), misses.end());
  std::vector<std::uint32_t> ids;
  std::vector<std::int32_t> steps;
  for (const auto& [id, m] : misses) {
    ids.push_back(id);
    steps.push_back(m);
  }
  w.put(ids);
  w.put(steps);
  std::vector<std::uint32_t> centre_ids;
  std::vector<double> centres;
  for (const auto& [id, m] : misses) {
    const auto it = centroid_.find(id);
    if (it == centroid_.end()) continue;
    centre_ids.push_back(id);
    centres.insert(centres.end(), {it->second.x(), it->second.y(), it->second.z()});
  }
  w.put(centre_ids);
  w.put(centres);
  return w.take();
}

void VolumeAssociationTracker::restoreState(const std::string& state) {
  detail::StateReader r(state);
  const auto tag = r.get<std::uint32_t>();
  if (tag != kVolumeStateTag && tag != kVolumeStateTag2) detail::StateReader::fail("not the state of an association tracker");
  ids_.restore(r);
  guard_.restore(r);
  std::map<FrameIndex, std::vector<std::uint32_t>> memory;
  const auto scans = r.get<std::uint64_t>();
  for (std::uint64_t i = 0; i < scans; ++i) {
    const auto frame = r.get<FrameIndex>();
    memory[frame] = r.vector<std::uint32_t>();
  }
  std::unordered_map<std::uint32_t, int> misses;
  const auto ids = r.vector<std::uint32_t>();
  const auto steps = r.vector<std::int32_t>();
  if (ids.size() != steps.size()) detail::StateReader::fail("track ids and their steps differ in number");
  for (std::size_t i = 0; i < ids.size(); ++i) {
    if (ids[i] == 0 || ids[i] > 0xFFFFu) detail::StateReader::fail("track id " + std::to_string(ids[i]) + " out of range");
    misses[ids[i]] = steps[i];
  }
  std::unordered_map<std::uint32_t, Eigen::Vector3d> centroid;
  if (tag == kVolumeStateTag2) {
    const auto centre_ids = r.vector<std::uint32_t>();
    const auto centres = r.vector<double>();
    if (centres.size() != 3 * centre_ids.size()) detail::StateReader::fail("track centroids and their ids differ in number");
    for (std::size_t i = 0; i < centre_ids.size(); ++i) {
      if (!misses.count(centre_ids[i])) detail::StateReader::fail("centroid of track " + std::to_string(centre_ids[i]) + ", which is not alive");
      const Eigen::Vector3d p(centres[3 * i], centres[3 * i + 1], centres[3 * i + 2]);
      if (!p.allFinite()) detail::StateReader::fail("centroid of track " + std::to_string(centre_ids[i]) + " is not finite");
      centroid[centre_ids[i]] = p;
    }
  }
  r.finish();
  memory_ = std::move(memory);
  misses_ = std::move(misses);
  centroid_ = std::move(centroid);
}

}  // namespace pls4d::tracking
