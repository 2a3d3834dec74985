#include "pls4d/metrics/panoptic_quality.hpp"

#include <algorithm>
#include <array>

#include "numpy_sum.hpp"

namespace pls4d::metrics {
namespace {

constexpr double kEps = 1e-15;

// evaluate_panoptic.py averages its per-class numbers in this order (things, then stuff, by
// name); averaging in the same order gives the same last digit.
constexpr std::array<const char*, 19> kReferenceOrder = {
    "car",      "truck",        "bicycle",  "motorcycle", "other-vehicle", "person",     "bicyclist",
    "motorcyclist", "road",     "sidewalk", "parking",    "other-ground",  "building",   "vegetation",
    "trunk",    "terrain",      "fence",    "pole",       "traffic-sign"};

std::vector<int> averagingOrder(const ClassSet& cs) {
  std::vector<int> included;
  for (int c = 0; c < cs.num_classes; ++c)
    if (cs.included(c)) included.push_back(c);
  std::vector<int> order;
  for (const char* name : kReferenceOrder) {
    for (int c : included)
      if (cs.names[static_cast<std::size_t>(c)] == name) order.push_back(c);
  }
  return order.size() == included.size() ? order : included;
}

double meanOf(const std::vector<double>& v, const std::vector<int>& classes) {
  std::vector<double> x;
  for (int c : classes) x.push_back(v[static_cast<std::size_t>(c)]);
  return detail::numpyMean(x);
}

struct Seg {
  std::uint32_t label;
  std::uint8_t cls;
  std::uint64_t size;
  bool matched;
};

}  // namespace

PanopticAccumulator::PanopticAccumulator(ClassSet classes, std::uint32_t min_points)
    : classes_(std::move(classes)), min_points_(min_points) {
  const auto nc = static_cast<std::size_t>(classes_.num_classes);
  tp_.assign(nc, 0);
  fp_.assign(nc, 0);
  fn_.assign(nc, 0);
  iou_sum_.assign(nc, 0.0);
}

void PanopticAccumulator::add(const std::vector<LabelPair>& pairs) {
  // Pairs are sorted by gt label, so ground-truth segments are runs; a label fixes the class.
  std::vector<Seg> gts, preds;
  for (const auto& p : pairs) {
    if (!classes_.included(p.gt_class)) continue;
    if (gts.empty() || gts.back().label != p.gt) gts.push_back(Seg{p.gt, p.gt_class, 0, false});
    gts.back().size += p.count;
    if (classes_.included(p.pred_class)) preds.push_back(Seg{p.pred, p.pred_class, p.count, false});
  }
  std::sort(preds.begin(), preds.end(), [](const Seg& a, const Seg& b) { return a.label < b.label; });
  std::size_t out = 0;
  for (std::size_t i = 0; i < preds.size();) {
    Seg s = preds[i];
    s.size = 0;
    for (; i < preds.size() && preds[i].label == s.label; ++i) s.size += preds[i].size;
    preds[out++] = s;
  }
  preds.resize(out);

  std::vector<std::vector<double>> ious(static_cast<std::size_t>(classes_.num_classes));
  std::size_t g = 0;
  for (const auto& p : pairs) {
    if (!classes_.included(p.gt_class) || p.gt_class != p.pred_class) continue;
    while (gts[g].label != p.gt) ++g;
    auto it = std::lower_bound(preds.begin(), preds.end(), p.pred,
                               [](const Seg& a, std::uint32_t l) { return a.label < l; });
    const double inter = static_cast<double>(p.count);
    const double iou = inter / static_cast<double>(gts[g].size + it->size - p.count);
    if (iou > 0.5) {  // unique: two segments cannot both overlap one by more than half
      ++tp_[p.gt_class];
      ious[p.gt_class].push_back(iou);
      gts[g].matched = true;
      it->matched = true;
    }
  }
  for (std::size_t c = 0; c < ious.size(); ++c)
    if (!ious[c].empty()) iou_sum_[c] += detail::numpySum(ious[c]);
  for (const auto& s : gts)
    if (!s.matched && s.size >= min_points_) ++fn_[s.cls];
  for (const auto& s : preds)
    if (!s.matched && s.size >= min_points_) ++fp_[s.cls];
}

void PanopticAccumulator::merge(const PanopticAccumulator& other) {
  for (std::size_t c = 0; c < tp_.size(); ++c) {
    tp_[c] += other.tp_[c];
    fp_[c] += other.fp_[c];
    fn_[c] += other.fn_[c];
    iou_sum_[c] += other.iou_sum_[c];
  }
}

PanopticResult PanopticAccumulator::result(const SemanticConfusion& confusion) const {
  const auto nc = static_cast<std::size_t>(classes_.num_classes);
  PanopticResult r;
  r.tp = tp_;
  r.fp = fp_;
  r.fn = fn_;
  r.sq_per_class.assign(nc, 0.0);
  r.rq_per_class = r.pq_per_class = r.iou_per_class = r.sq_per_class;
  const auto st = confusion.stats(classes_.ignored);
  for (std::size_t c = 0; c < nc; ++c) {
    const double tp = static_cast<double>(tp_[c]);
    r.sq_per_class[c] = iou_sum_[c] / std::max(tp, kEps);
    r.rq_per_class[c] = tp / std::max(tp + 0.5 * static_cast<double>(fp_[c]) + 0.5 * static_cast<double>(fn_[c]), kEps);
    r.pq_per_class[c] = r.sq_per_class[c] * r.rq_per_class[c];
    r.iou_per_class[c] = st.tp[c] / std::max(st.tp[c] + st.fp[c] + st.fn[c], kEps);
  }
  const std::vector<int> all = averagingOrder(classes_);
  std::vector<int> things, stuff, included;
  for (int c : all) (classes_.isThing(c) ? things : stuff).push_back(c);
  for (int c = 0; c < classes_.num_classes; ++c)
    if (classes_.included(c)) included.push_back(c);
  r.pq = meanOf(r.pq_per_class, all);
  r.sq = meanOf(r.sq_per_class, all);
  r.rq = meanOf(r.rq_per_class, all);
  r.pq_things = meanOf(r.pq_per_class, things);
  r.sq_things = meanOf(r.sq_per_class, things);
  r.rq_things = meanOf(r.rq_per_class, things);
  r.pq_stuff = meanOf(r.pq_per_class, stuff);
  r.sq_stuff = meanOf(r.sq_per_class, stuff);
  r.rq_stuff = meanOf(r.rq_per_class, stuff);
  std::vector<double> dagger;
  for (int c : things) dagger.push_back(r.pq_per_class[static_cast<std::size_t>(c)]);
  for (int c : stuff) dagger.push_back(r.iou_per_class[static_cast<std::size_t>(c)]);
  r.pq_dagger = detail::numpyMean(dagger);
  r.miou = meanOf(r.iou_per_class, included);
  return r;
}

}  // namespace pls4d::metrics
