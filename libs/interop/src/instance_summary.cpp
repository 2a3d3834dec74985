#include "pls4d/interop/instance_summary.hpp"

#include <algorithm>
#include <limits>
#include <unordered_map>

#include "pls4d/core/error.hpp"

namespace pls4d::interop {
namespace {

struct Accumulator {
  std::map<std::uint32_t, std::uint32_t> class_votes;
  std::uint32_t count = 0;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(std::numeric_limits<float>::max());
  Eigen::Vector3f hi = Eigen::Vector3f::Constant(std::numeric_limits<float>::lowest());
};

}  // namespace

std::vector<Instance> summariseInstances(const PointCloud& sensor_points, const std::vector<std::uint32_t>& labels) {
  if (labels.size() != sensor_points.size())
    throw Error(ErrorCode::kInvalidArgument, "instance summary",
                std::to_string(labels.size()) + " labels for " + std::to_string(sensor_points.size()) + " points");
  std::unordered_map<std::uint32_t, Accumulator> acc;
  for (std::size_t i = 0; i < labels.size(); ++i) {
    const std::uint32_t id = labels[i] >> 16;
    if (id == 0) continue;
    Accumulator& a = acc[id];
    const Eigen::Vector3f p = sensor_points.xyz(i);
    ++a.class_votes[labels[i] & 0xFFFFu];
    ++a.count;
    a.sum += p.cast<double>();
    a.lo = a.lo.cwiseMin(p);
    a.hi = a.hi.cwiseMax(p);
  }
  std::vector<Instance> out;
  out.reserve(acc.size());
  for (const auto& [id, a] : acc) {
    Instance inst;
    inst.track_id = id;
    // The tracker gives an instance one class; a vote keeps the summary right if it ever does not.
    inst.semantic_id = std::max_element(a.class_votes.begin(), a.class_votes.end(),
                                        [](const auto& x, const auto& y) { return x.second < y.second; })
                           ->first;
    inst.point_count = a.count;
    const Eigen::Vector3d c = a.sum / static_cast<double>(a.count);
    for (int k = 0; k < 3; ++k) {
      inst.centroid[k] = static_cast<float>(c[k]);
      inst.box_min[k] = a.lo[k];
      inst.box_max[k] = a.hi[k];
    }
    out.push_back(inst);
  }
  std::sort(out.begin(), out.end(), [](const Instance& x, const Instance& y) { return x.track_id < y.track_id; });
  return out;
}

void InstanceVelocities::update(std::vector<Instance>& instances, const SequenceId& sequence, FrameIndex frame,
                                const Pose& sensor_to_world) {
  // A new sequence, or the same one replayed from an earlier frame: no motion to compare with.
  if (sequence != sequence_ || (has_frame_ && frame < last_frame_)) {
    tracks_.clear();
    sequence_ = sequence;
  }
  has_frame_ = true;
  last_frame_ = frame;
  const Eigen::Matrix3d world_to_sensor = sensor_to_world.rotation().transpose();
  for (Instance& inst : instances) {
    const Eigen::Vector3d local(inst.centroid[0], inst.centroid[1], inst.centroid[2]);
    const Eigen::Vector3d world = sensor_to_world * local;
    auto it = tracks_.find(inst.track_id);
    inst.has_velocity = false;
    inst.velocity = {0.0f, 0.0f, 0.0f};
    if (it != tracks_.end() && frame > it->second.frame &&
        frame - it->second.frame <= static_cast<FrameIndex>(max_gap_frames_)) {
      const double dt = static_cast<double>(frame - it->second.frame) * scan_period_s_;
      const Eigen::Vector3d v = world_to_sensor * ((world - it->second.world_centroid) / dt);
      inst.has_velocity = true;
      for (int k = 0; k < 3; ++k) inst.velocity[k] = static_cast<float>(v[k]);
    }
    tracks_[inst.track_id] = Seen{world, frame};
  }
  // Forget tracks gone for longer than the gap, so the table stays as small as the scene.
  for (auto it = tracks_.begin(); it != tracks_.end();) {
    if (frame >= it->second.frame && frame - it->second.frame > static_cast<FrameIndex>(max_gap_frames_))
      it = tracks_.erase(it);
    else
      ++it;
  }
}

}  // namespace pls4d::interop
