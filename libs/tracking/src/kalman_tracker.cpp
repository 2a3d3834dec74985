#include "kalman_tracker.hpp"

#include <algorithm>
#include <limits>

#include <Eigen/Cholesky>

#include "pls4d/tracking/hungarian.hpp"

namespace pls4d::tracking {

KalmanTracker::KalmanTracker(const TrackerOptions& options, const LabelConfig& labels)
    : options_(options), raw_lut_(detail::rawLut(labels)), ids_(static_cast<std::uint32_t>(options.first_track_id)) {
  validate(options_, "TrackerOptions");
}

std::vector<KalmanTracker::Detection> KalmanTracker::detections(const TrackerInput& in) const {
  std::uint32_t num_local = 0;
  for (std::size_t i = 0; i < in.num_points; ++i) num_local = std::max(num_local, in.instance[i]);
  struct Acc {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
    Eigen::Vector3d hi = -lo;
    int count = 0;
  };
  std::vector<Acc> acc(static_cast<std::size_t>(num_local) + 1);
  for (std::size_t i = 0; i < in.num_points; ++i) {
    // Single-scan detections: only the current scan's points count.
    if (in.instance[i] == 0 || in.source_frame[i] != in.current_frame) continue;
    const Eigen::Vector3d p(in.xyz[3 * i], in.xyz[3 * i + 1], in.xyz[3 * i + 2]);
    auto& a = acc[in.instance[i]];
    a.sum += p;
    a.lo = a.lo.cwiseMin(p);
    a.hi = a.hi.cwiseMax(p);
    ++a.count;
  }
  std::vector<Detection> out;
  for (std::size_t k = 1; k < acc.size(); ++k) {
    if (acc[k].count < options_.kalman.min_detection_points) continue;
    out.push_back({static_cast<std::uint32_t>(k), acc[k].sum / acc[k].count, acc[k].hi - acc[k].lo});
  }
  return out;
}

void KalmanTracker::predict(Track& t, double dt) const {
  const auto& k = options_.kalman;
  Cov f = Cov::Identity();
  f.block<3, 3>(0, 3) = Eigen::Matrix3d::Identity() * dt;
  Cov q = Cov::Zero();
  q.diagonal().segment<3>(0).setConstant(k.process_noise_position * dt);
  q.diagonal().segment<3>(3).setConstant(k.process_noise_velocity * dt);
  q.diagonal().segment<3>(6).setConstant(k.process_noise_extent * dt);
  t.x = f * t.x;
  t.p = f * t.p * f.transpose() + q;
}

void KalmanTracker::update(Track& t, const Detection& d) const {
  const auto& k = options_.kalman;
  Eigen::Matrix<double, 6, 9> h = Eigen::Matrix<double, 6, 9>::Zero();
  h.block<3, 3>(0, 0).setIdentity();
  h.block<3, 3>(3, 6).setIdentity();
  Eigen::Matrix<double, 6, 6> r = Eigen::Matrix<double, 6, 6>::Zero();
  r.diagonal().segment<3>(0).setConstant(k.measurement_noise_position);
  r.diagonal().segment<3>(3).setConstant(k.measurement_noise_extent);
  Eigen::Matrix<double, 6, 1> z;
  z << d.centroid, d.extent;
  const Eigen::Matrix<double, 6, 1> innovation = z - h * t.x;
  const Eigen::Matrix<double, 6, 6> s = h * t.p * h.transpose() + r;
  // K = P H^T S^-1, with S symmetric positive definite: solve instead of inverting.
  const Eigen::Matrix<double, 9, 6> gain = s.ldlt().solve(h * t.p).transpose();
  t.x += gain * innovation;
  t.p = (Cov::Identity() - gain * h) * t.p;
}

TrackResult KalmanTracker::track(const TrackerInput& in) {
  detail::validateInput(in, true);
  const bool fresh = guard_.startsNewSequence(in);
  if (fresh) tracks_.clear();
  const double dt = fresh ? 1.0 : static_cast<double>(in.current_frame - last_frame_);
  last_frame_ = in.current_frame;
  const auto& ko = options_.kalman;

  for (auto& t : tracks_) predict(t, dt);
  const std::vector<Detection> dets = detections(in);

  // Distance cost; pairs beyond the gate cost more than any allowed solution could.
  std::vector<int> det_of_track(tracks_.size(), -1);
  if (!tracks_.empty() && !dets.empty()) {
    const double forbidden = 1e6;
    Eigen::MatrixXd cost(static_cast<Eigen::Index>(tracks_.size()), static_cast<Eigen::Index>(dets.size()));
    for (std::size_t a = 0; a < tracks_.size(); ++a)
      for (std::size_t b = 0; b < dets.size(); ++b) {
        const double dist = (tracks_[a].x.head<3>() - dets[b].centroid).norm();
        cost(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b)) = dist <= ko.gate_m ? dist : forbidden;
      }
    det_of_track = solveAssignment(cost);
    for (std::size_t a = 0; a < tracks_.size(); ++a)
      if (det_of_track[a] >= 0 && cost(static_cast<Eigen::Index>(a), det_of_track[a]) >= forbidden) det_of_track[a] = -1;
  }

  std::uint32_t num_local = 0;
  for (std::size_t i = 0; i < in.num_points; ++i) num_local = std::max(num_local, in.instance[i]);
  std::vector<std::uint32_t> track_of_local(static_cast<std::size_t>(num_local) + 1, 0);
  std::vector<char> det_used(dets.size(), 0);
  auto in_use = [this](std::uint32_t id) {
    return std::any_of(tracks_.begin(), tracks_.end(), [id](const Track& t) { return t.id == id; });
  };
  for (std::size_t a = 0; a < tracks_.size(); ++a) {
    Track& t = tracks_[a];
    if (det_of_track[a] < 0) {
      ++t.misses;
      continue;
    }
    const Detection& d = dets[static_cast<std::size_t>(det_of_track[a])];
    det_used[static_cast<std::size_t>(det_of_track[a])] = 1;
    update(t, d);
    ++t.hits;
    t.misses = 0;
    if (t.id == 0 && t.hits >= ko.min_hits) t.id = ids_.next(in_use);
    track_of_local[d.local] = t.id;
  }
  tracks_.erase(std::remove_if(tracks_.begin(), tracks_.end(), [&](const Track& t) { return t.misses > ko.max_age; }),
                tracks_.end());
  for (std::size_t b = 0; b < dets.size(); ++b) {
    if (det_used[b]) continue;
    Track t;
    t.x.setZero();
    t.x.head<3>() = dets[b].centroid;
    t.x.tail<3>() = dets[b].extent;
    t.p = Cov::Identity() * ko.measurement_noise_position;
    t.p.diagonal().segment<3>(3).setConstant(ko.initial_velocity_variance);
    t.p.diagonal().segment<3>(6).setConstant(ko.measurement_noise_extent);
    t.hits = 1;
    if (t.hits >= ko.min_hits) t.id = ids_.next(in_use);
    track_of_local[dets[b].local] = t.id;
    tracks_.push_back(t);
  }

  TrackResult result;
  for (std::size_t c = 1; c < track_of_local.size(); ++c)
    if (track_of_local[c] != 0) result.assignment.emplace_back(static_cast<std::uint32_t>(c), track_of_local[c]);
  result.track_id.resize(in.num_points);
  for (std::size_t i = 0; i < in.num_points; ++i) result.track_id[i] = track_of_local[in.instance[i]];
  detail::writeLabels(in, raw_lut_, options_.min_output_points, result);
  return result;
}

namespace {
constexpr std::uint32_t kKalmanStateTag = 0x504C4B46;  // "PLKF"
}  // namespace

std::string KalmanTracker::saveState() const {
  detail::StateWriter w;
  w.put(kKalmanStateTag);
  ids_.save(w);
  guard_.save(w);
  w.put(last_frame_);
  w.put<std::uint64_t>(tracks_.size());
  for (const Track& t : tracks_) {
    w.put(std::vector<double>(t.x.data(), t.x.data() + t.x.size()));
    w.put(std::vector<double>(t.p.data(), t.p.data() + t.p.size()));
    w.put<std::int32_t>(t.hits);
    w.put<std::int32_t>(t.misses);
    w.put(t.id);
  }
  return w.take();
}

void KalmanTracker::restoreState(const std::string& state) {
  detail::StateReader r(state);
  if (r.get<std::uint32_t>() != kKalmanStateTag) detail::StateReader::fail("not the state of a Kalman tracker");
  ids_.restore(r);
  guard_.restore(r);
  const auto last_frame = r.get<FrameIndex>();
  const auto count = r.get<std::uint64_t>();
  std::vector<Track> tracks;
  for (std::uint64_t i = 0; i < count; ++i) {
    Track t;
    const auto x = r.vector<double>();
    const auto p = r.vector<double>();
    if (x.size() != static_cast<std::size_t>(t.x.size()) || p.size() != static_cast<std::size_t>(t.p.size())) {
      detail::StateReader::fail("track " + std::to_string(i) + " has a state of another size");
    }
    std::copy(x.begin(), x.end(), t.x.data());
    std::copy(p.begin(), p.end(), t.p.data());
    t.hits = r.get<std::int32_t>();
    t.misses = r.get<std::int32_t>();
    t.id = r.get<std::uint32_t>();
    tracks.push_back(t);
  }
  r.finish();
  last_frame_ = last_frame;
  tracks_ = std::move(tracks);
}

}  // namespace pls4d::tracking
