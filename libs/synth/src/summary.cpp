#include "pls4d/synth/summary.hpp"

#include <algorithm>
#include <numeric>

#include <fmt/format.h>

#include "pls4d/core/ids.hpp"

namespace pls4d::synth {

SummaryBuilder::SummaryBuilder(const LabelConfig& labels) : labels_(labels) {
  summary_.class_points.assign(static_cast<std::size_t>(labels.numClasses()), 0);
}

void SummaryBuilder::beginSequence(const std::vector<ObjectInfo>& objects) {
  objects_ = objects;
  seen_.assign(objects.size(), false);
}

void SummaryBuilder::addFrame(const std::vector<std::uint32_t>& labels) {
  ++summary_.frames;
  points_.push_back(labels.size());
  const auto& lut = labels_.learningLut();
  for (const std::uint32_t l : labels) {
    const std::uint8_t c = lut[semanticOf(l)];
    if (c < summary_.class_points.size()) ++summary_.class_points[c];
    const std::uint32_t inst = instanceOf(l);
    if (inst > 0 && inst <= seen_.size()) seen_[inst - 1] = true;
  }
}

void SummaryBuilder::endSequence() {
  ++summary_.sequences;
  for (std::size_t i = 0; i < objects_.size(); ++i) {
    if (!seen_[i]) continue;
    const int c = labels_.toLearning(objects_[i].semantic);
    ++summary_.instances[c][objects_[i].moving ? 1 : 0];
  }
}

SynthSummary SummaryBuilder::finish(double seconds) {
  SynthSummary s = summary_;
  s.seconds = seconds;
  if (!points_.empty()) {
    std::vector<std::size_t> p = points_;
    std::sort(p.begin(), p.end());
    s.points_min = p.front();
    s.points_max = p.back();
    s.points_median = p[p.size() / 2];
  }
  return s;
}

std::string SynthSummary::format(const LabelConfig& labels) const {
  std::string out = fmt::format("{} sequence(s), {} frames in {:.1f} s ({:.1f} scans/s)\n", sequences, frames,
                                seconds, seconds > 0 ? static_cast<double>(frames) / seconds : 0.0);
  out += fmt::format("points per scan: min {}  median {}  max {}\n", points_min, points_median, points_max);
  const double total = static_cast<double>(std::accumulate(class_points.begin(), class_points.end(), std::uint64_t{0}));
  out += "point share per class:\n";
  for (std::size_t c = 0; c < class_points.size(); ++c) {
    if (class_points[c] == 0) continue;
    out += fmt::format("  {:>2} {:<14} {:6.2f} %\n", c, labels.className(static_cast<int>(c)),
                       total > 0 ? 100.0 * static_cast<double>(class_points[c]) / total : 0.0);
  }
  std::size_t parked = 0, moving = 0;
  out += "thing instances seen (parked / moving):\n";
  for (const auto& [c, n] : instances) {
    out += fmt::format("  {:>2} {:<14} {:4} / {:4}\n", c, labels.className(c), n[0], n[1]);
    parked += n[0];
    moving += n[1];
  }
  out += fmt::format("  total          {:4} / {:4}\n", parked, moving);
  return out;
}

}  // namespace pls4d::synth
