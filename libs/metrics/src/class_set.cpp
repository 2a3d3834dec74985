#include "pls4d/metrics/class_set.hpp"

namespace pls4d::metrics {

ClassSet ClassSet::from(const LabelConfig& labels) {
  ClassSet s;
  s.num_classes = labels.numClasses();
  for (int c = 0; c < s.num_classes; ++c) {
    s.ignored.push_back(labels.isIgnored(c));
    s.thing.push_back(labels.isThing(c));
    s.names.push_back(labels.className(c));
  }
  return s;
}

}  // namespace pls4d::metrics
