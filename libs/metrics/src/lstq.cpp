#include "pls4d/metrics/lstq.hpp"

#include <algorithm>
#include <cmath>
#include <tuple>

#include "numpy_sum.hpp"

namespace pls4d::metrics {
namespace {

constexpr double kEps = 1e-15;  // the reference's guard against empty unions

struct Segment {
  std::uint8_t cls;
  std::uint32_t id;
  std::uint64_t count;
  std::uint32_t tube;  // index into the class's tubes when valid
  bool valid;
};

}  // namespace

LstqAccumulator::LstqAccumulator(ClassSet classes, std::uint32_t min_inst_points)
    : classes_(std::move(classes)), min_inst_points_(min_inst_points) {}

LstqAccumulator::SequenceState& LstqAccumulator::state(const SequenceId& sequence) {
  auto it = sequence_index_.find(sequence);
  if (it != sequence_index_.end()) return sequences_[it->second];
  sequence_index_.emplace(sequence, sequences_.size());
  sequences_.emplace_back();
  sequences_.back().id = sequence;
  sequences_.back().classes.resize(static_cast<std::size_t>(classes_.num_classes));
  return sequences_.back();
}

LstqAccumulator::GtTube& LstqAccumulator::tube(ClassTubes& c, std::uint32_t id) {
  auto [it, inserted] = c.index.emplace(id, static_cast<std::uint32_t>(c.tubes.size()));
  if (inserted) {
    c.tubes.emplace_back();
    c.tubes.back().id = id;
  }
  return c.tubes[it->second];
}

std::uint32_t LstqAccumulator::predSlot(SequenceState& s, std::uint32_t id) {
  auto [it, inserted] = s.pred_index.emplace(id, static_cast<std::uint32_t>(s.pred_ids.size()));
  if (inserted) {
    s.pred_ids.push_back(id);
    s.pred_sizes.push_back(0);
  }
  return it->second;
}

void LstqAccumulator::add(const SequenceId& sequence, const std::vector<LabelPair>& pairs) {
  SequenceState& s = state(sequence);

  // Predicted tubes: id != 0, counted where the predicted class is included. A new id enters
  // the order at the first class it appears in (the reference loops classes, then ids).
  std::vector<std::tuple<std::uint32_t, std::uint8_t, std::uint64_t>> preds;  // id, class, count
  std::vector<Segment> segments;
  for (const auto& p : pairs) {
    if (!classes_.included(p.gt_class)) continue;
    if (p.predInstance() != 0 && classes_.included(p.pred_class)) preds.emplace_back(p.predInstance(), p.pred_class, p.count);
    if (p.gtInstance() != 0) segments.push_back(Segment{p.gt_class, p.gtInstance(), p.count, 0, false});
  }
  std::sort(preds.begin(), preds.end());
  std::vector<std::tuple<std::uint8_t, std::uint32_t, std::uint64_t>> totals;  // first class, id, count
  for (std::size_t i = 0; i < preds.size();) {
    const auto [id, first_class, unused] = preds[i];
    std::uint64_t count = 0;
    for (; i < preds.size() && std::get<0>(preds[i]) == id; ++i) count += std::get<2>(preds[i]);
    totals.emplace_back(first_class, id, count);
  }
  std::sort(totals.begin(), totals.end());
  for (const auto& [first_class, id, count] : totals) s.pred_sizes[predSlot(s, id)] += count;

  // Ground-truth segments of this frame: (class, id) with more than min_inst_points points.
  std::sort(segments.begin(), segments.end(),
            [](const Segment& a, const Segment& b) { return a.cls != b.cls ? a.cls < b.cls : a.id < b.id; });
  std::size_t out = 0;
  for (std::size_t i = 0; i < segments.size();) {
    Segment seg = segments[i];
    seg.count = 0;
    for (; i < segments.size() && segments[i].cls == seg.cls && segments[i].id == seg.id; ++i) seg.count += segments[i].count;
    seg.valid = seg.count > min_inst_points_;
    if (seg.valid) {
      ClassTubes& c = s.classes[seg.cls];
      tube(c, seg.id).size += seg.count;
      seg.tube = c.index.at(seg.id);
    }
    segments[out++] = seg;
  }
  segments.resize(out);

  // Intersections of valid segments with every predicted id (whatever class it predicts).
  for (const auto& p : pairs) {
    if (!classes_.included(p.gt_class) || p.gtInstance() == 0 || p.predInstance() == 0) continue;
    const auto it = std::lower_bound(segments.begin(), segments.end(), std::make_pair(p.gt_class, p.gtInstance()),
                                     [](const Segment& a, const std::pair<std::uint8_t, std::uint32_t>& k) {
                                       return a.cls != k.first ? a.cls < k.first : a.id < k.second;
                                     });
    if (it == segments.end() || !it->valid) continue;
    s.classes[p.gt_class].tubes[it->tube].intersections[p.predInstance()] += p.count;
  }
}

void LstqAccumulator::merge(const LstqAccumulator& other) {
  for (const auto& os : other.sequences_) {
    SequenceState& s = state(os.id);
    for (std::size_t i = 0; i < os.pred_ids.size(); ++i) s.pred_sizes[predSlot(s, os.pred_ids[i])] += os.pred_sizes[i];
    for (std::size_t c = 0; c < os.classes.size() && c < s.classes.size(); ++c) {
      for (const auto& ot : os.classes[c].tubes) {
        GtTube& t = tube(s.classes[c], ot.id);
        t.size += ot.size;
        for (const auto& [pid, n] : ot.intersections) t.intersections[pid] += n;
      }
    }
  }
}

LstqResult LstqAccumulator::result(const SemanticConfusion& confusion) const {
  const auto nc = static_cast<std::size_t>(classes_.num_classes);
  LstqResult r;
  r.assoc_per_class.assign(nc, 0.0);
  r.tubes_per_class.assign(nc, 0);
  std::vector<double> aq(nc, 0.0);
  double aq_all = 0.0;
  std::vector<std::tuple<std::uint32_t, std::uint64_t, std::uint64_t>> terms;  // pred order, TPA, |p|
  for (const auto& s : sequences_) {
    for (std::size_t c = 0; c < nc; ++c) {
      if (!classes_.included(static_cast<int>(c))) continue;
      const ClassTubes& ct = s.classes[c];
      r.tubes_per_class[c] += ct.tubes.size();
      double outer = 0.0;
      for (const GtTube& t : ct.tubes) {
        terms.clear();
        for (const auto& [pid, tpa] : t.intersections) {
          const auto it = s.pred_index.find(pid);
          if (it != s.pred_index.end()) terms.emplace_back(it->second, tpa, s.pred_sizes[it->second]);
        }
        std::sort(terms.begin(), terms.end());  // the reference's order, for identical rounding
        double inner = 0.0;
        for (const auto& [order, tpa, psize] : terms) {
          const double tp = static_cast<double>(tpa);
          // Eq. 3: |p n g| * IoU(p, g), sizes accumulated over the whole sequence.
          inner += tp * (tp / static_cast<double>(t.size + psize - tpa));
        }
        outer += 1.0 / static_cast<double>(t.size) * inner;
      }
      aq[c] += outer;
      aq_all += outer;  // stuff tubes (stuff ids != 0) add here too, as in the reference
    }
  }
  std::uint64_t thing_tubes = 0;
  for (std::size_t c = 0; c < nc; ++c) {
    if (classes_.isThing(static_cast<int>(c))) thing_tubes += r.tubes_per_class[c];
    r.assoc_per_class[c] = aq[c] / std::max(static_cast<double>(r.tubes_per_class[c]), kEps);
  }
  r.s_assoc = aq_all / static_cast<double>(thing_tubes);  // NaN without thing tubes, as numpy

  const auto st = confusion.stats(classes_.ignored);
  r.iou_per_class.assign(nc, 0.0);
  std::size_t present = 0;
  std::vector<double> things, stuff;
  for (std::size_t c = 0; c < nc; ++c) {
    const double uni = st.tp[c] + st.fp[c] + st.fn[c];
    if (uni != 0.0) ++present;
    r.iou_per_class[c] = st.tp[c] / std::max(uni, kEps);
    if (classes_.isThing(static_cast<int>(c))) things.push_back(r.iou_per_class[c]);
    if (classes_.isStuff(static_cast<int>(c))) stuff.push_back(r.iou_per_class[c]);
  }
  // Eq. 4 over classes with non-zero union, class 0 included (predicting 0 on valid points).
  r.s_cls = detail::numpySum(r.iou_per_class) / static_cast<double>(present);
  r.iou_things = detail::numpyMean(things);
  r.iou_stuff = detail::numpyMean(stuff);
  r.lstq = std::sqrt(r.s_assoc * r.s_cls);
  return r;
}

}  // namespace pls4d::metrics
