#include "pls4d/metrics/mots.hpp"

#include <algorithm>
#include <map>

namespace pls4d::metrics {
namespace {

constexpr double kTiny = 1e-8;  // the reference's denominators carry +1e-8

inline std::uint64_t key(std::uint32_t hi, std::uint32_t lo) { return (static_cast<std::uint64_t>(hi) << 32) | lo; }

struct PredGroup {
  std::uint64_t total = 0;
  std::map<std::uint8_t, std::uint64_t> per_class;
  int segment = 0;
};

}  // namespace

MotsAccumulator::MotsAccumulator(ClassSet classes, std::uint32_t min_points, std::uint32_t min_pred_instance_id)
    : classes_(std::move(classes)), min_points_(min_points), min_pred_id_(min_pred_instance_id) {
  const auto nc = static_cast<std::size_t>(classes_.num_classes);
  tp_.assign(nc, 0);
  fp_ = fn_ = ids_ = tp_;
  iou_sum_.assign(nc, 0.0);
  soft_ids_ = iou_sum_;
}

void MotsAccumulator::addSwitch(int cls, double iou) {
  ++ids_[static_cast<std::size_t>(cls)];
  soft_ids_[static_cast<std::size_t>(cls)] += iou;  // soft IDS weighs a switch by its IoU
}

void MotsAccumulator::add(const SequenceId& sequence, const std::vector<LabelPair>& pairs) {
  // Segment 0 is void on both sides. Ground truth: one segment per stuff class, one per thing
  // (class, id) with >= min_points points (smaller ones become void).
  std::vector<int> gt_cat{-1}, pred_cat{-1};
  std::vector<std::uint64_t> gt_track{0}, pred_track{0};
  std::map<std::uint64_t, std::uint64_t> thing_size;  // (class, id) -> points
  for (const auto& p : pairs)
    if (classes_.isThing(p.gt_class)) thing_size[key(p.gt_class, p.gtInstance())] += p.count;
  std::map<std::uint64_t, int> gt_seg;  // (class, id) or (class, ~0) for stuff -> segment
  auto gtSegment = [&](const LabelPair& p) -> int {
    std::uint64_t k;
    if (classes_.isStuff(p.gt_class)) {
      k = key(p.gt_class, ~0u);
    } else if (classes_.isThing(p.gt_class) && thing_size[key(p.gt_class, p.gtInstance())] >= min_points_) {
      k = key(p.gt_class, p.gtInstance());
    } else {
      return 0;
    }
    auto [it, inserted] = gt_seg.emplace(k, static_cast<int>(gt_cat.size()));
    if (inserted) {
      gt_cat.push_back(p.gt_class);
      gt_track.push_back(classes_.isThing(p.gt_class) ? k : 0);
    }
    return it->second;
  };

  // Prediction: ids >= min_pred_id with >= min_points points are thing segments of their
  // majority class (ties: the smaller class, like np.argmax); the rest per stuff class.
  std::map<std::uint32_t, PredGroup> groups;
  for (const auto& p : pairs) {
    if (p.predInstance() < min_pred_id_) continue;
    PredGroup& g = groups[p.predInstance()];
    g.total += p.count;
    g.per_class[p.pred_class] += p.count;
  }
  for (auto& [id, g] : groups) {
    if (g.total < min_points_) continue;
    std::uint8_t best = 0;
    std::uint64_t best_n = 0;
    for (const auto& [c, n] : g.per_class)
      if (n > best_n) best = c, best_n = n;
    g.segment = static_cast<int>(pred_cat.size());
    pred_cat.push_back(best);
    pred_track.push_back((static_cast<std::uint64_t>(id) << 8) | best);
  }
  std::map<std::uint8_t, int> pred_stuff_seg;
  auto predSegment = [&](const LabelPair& p) -> int {
    if (p.predInstance() >= min_pred_id_) {
      const auto it = groups.find(p.predInstance());
      if (it->second.segment > 0) return it->second.segment;
    }
    if (!classes_.isStuff(p.pred_class)) return 0;
    auto [it, inserted] = pred_stuff_seg.emplace(p.pred_class, static_cast<int>(pred_cat.size()));
    if (inserted) {
      pred_cat.push_back(p.pred_class);
      pred_track.push_back(0);
    }
    return it->second;
  };

  std::vector<std::pair<int, int>> cell(pairs.size());
  for (std::size_t i = 0; i < pairs.size(); ++i) cell[i] = {gtSegment(pairs[i]), predSegment(pairs[i])};
  const std::size_t ng = gt_cat.size(), np = pred_cat.size();
  if (ng <= 1) return;  // a frame without ground-truth segments counts nothing (reference)
  std::vector<double> conf(ng * np, 0.0), rows(ng, 0.0), cols(np, 0.0);
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const auto [g, p] = cell[i];
    const double n = static_cast<double>(pairs[i].count);
    conf[static_cast<std::size_t>(g) * np + static_cast<std::size_t>(p)] += n;
    rows[static_cast<std::size_t>(g)] += n;
    cols[static_cast<std::size_t>(p)] += n;
  }

  std::vector<bool> pred_matched(np, false);
  std::vector<double> frame_iou(tp_.size(), 0.0);
  TrackMap& tracks = tracks_[sequence];
  for (std::size_t g = 1; g < ng; ++g) {
    bool matched = false;
    for (std::size_t p = 1; p < np && !matched; ++p) {
      const double c = conf[g * np + p];
      if (c == 0.0 || gt_cat[g] != pred_cat[p]) continue;
      // Void ground-truth points of the prediction are left out of the union.
      const double iou = c / ((cols[p] - conf[p]) + rows[g] - c);
      if (!(iou > 0.5)) continue;
      matched = true;
      pred_matched[p] = true;
      const auto cls = static_cast<std::size_t>(gt_cat[g]);
      ++tp_[cls];
      frame_iou[cls] += iou;
      if (gt_track[g] != 0) {
        Track& t = tracks[gt_track[g]];
        if (!t.matched) {
          t.matched = true;
          t.first_pred = t.last_pred = pred_track[p];
          t.first_iou = iou;
        } else {
          // An ID switch: the matched prediction differs from the last matched one; frames
          // without a match in between do not reset it.
          if (t.last_pred != pred_track[p]) addSwitch(gt_cat[g], iou);
          t.last_pred = pred_track[p];
        }
      }
    }
    if (!matched) ++fn_[static_cast<std::size_t>(gt_cat[g])];
  }
  for (std::size_t c = 0; c < frame_iou.size(); ++c) iou_sum_[c] += frame_iou[c];
  for (std::size_t p = 1; p < np; ++p) {
    // An unmatched prediction mostly on void ground truth is no false positive.
    if (!pred_matched[p] && cols[p] > 0.0 && conf[p] / cols[p] <= 0.5) ++fp_[static_cast<std::size_t>(pred_cat[p])];
  }
}

void MotsAccumulator::merge(const MotsAccumulator& other) {
  for (std::size_t c = 0; c < tp_.size(); ++c) {
    tp_[c] += other.tp_[c];
    fp_[c] += other.fp_[c];
    fn_[c] += other.fn_[c];
    ids_[c] += other.ids_[c];
    iou_sum_[c] += other.iou_sum_[c];
    soft_ids_[c] += other.soft_ids_[c];
  }
  for (const auto& [seq, other_tracks] : other.tracks_) {
    TrackMap& mine = tracks_[seq];
    for (const auto& [k, ot] : other_tracks) {
      if (!ot.matched) continue;
      Track& t = mine[k];
      if (!t.matched) {
        t = ot;
        continue;
      }
      if (t.last_pred != ot.first_pred) addSwitch(static_cast<int>(k >> 32), ot.first_iou);
      t.last_pred = ot.last_pred;
    }
  }
}

MotsResult MotsAccumulator::result() const {
  const auto nc = tp_.size();
  MotsResult r;
  r.tp = tp_;
  r.fp = fp_;
  r.fn = fn_;
  r.ids = ids_;
  r.iou_sum = iou_sum_;
  r.soft_ids = soft_ids_;
  r.precision.assign(nc, 0.0);
  r.recall = r.motsa_per_class = r.smotsa_per_class = r.motsp_per_class = r.ptq_per_class = r.sptq_per_class =
      r.precision;
  double things = 0, stuff = 0, all = 0;
  for (std::size_t c = 0; c < nc; ++c) {
    const auto tp = static_cast<double>(tp_[c]), fp = static_cast<double>(fp_[c]), fn = static_cast<double>(fn_[c]);
    const auto ids = static_cast<double>(ids_[c]);
    r.precision[c] = tp / (tp + fp);
    r.recall[c] = tp / (tp + fn);
    r.motsa_per_class[c] = (tp - fp - ids) / (tp + fn + kTiny);
    r.smotsa_per_class[c] = (iou_sum_[c] - fp - ids) / (tp + fn + kTiny);
    r.motsp_per_class[c] = iou_sum_[c] / (tp + kTiny);
    double denom = tp + 0.5 * (fp + fn);
    if (denom == 0.0) denom = 1.0;
    r.ptq_per_class[c] = (iou_sum_[c] - ids) / denom;
    r.sptq_per_class[c] = (iou_sum_[c] - soft_ids_[c]) / denom;
    const int ci = static_cast<int>(c);
    if (classes_.isThing(ci)) {
      r.motsa += r.motsa_per_class[c];
      r.smotsa += r.smotsa_per_class[c];
      r.motsp += r.motsp_per_class[c];
      r.ptq_things += r.ptq_per_class[c];
      r.sptq_things += r.sptq_per_class[c];
      ++things;
    } else if (classes_.isStuff(ci)) {
      r.ptq_stuff += r.ptq_per_class[c];
      r.sptq_stuff += r.sptq_per_class[c];
      ++stuff;
    }
    if (classes_.included(ci)) {
      r.ptq += r.ptq_per_class[c];
      r.sptq += r.sptq_per_class[c];
      ++all;
    }
  }
  r.motsa /= things;
  r.smotsa /= things;
  r.motsp /= things;
  r.ptq_things /= things + kTiny;
  r.sptq_things /= things + kTiny;
  r.ptq_stuff /= stuff + kTiny;
  r.sptq_stuff /= stuff + kTiny;
  r.ptq /= all + kTiny;
  r.sptq /= all + kTiny;
  return r;
}

}  // namespace pls4d::metrics
