#pragma once
#include <string>
#include <vector>

#include "pls4d/core/label_config.hpp"

namespace pls4d::metrics {

// The learning classes as the evaluators see them: which are ignored (class 0 in
// SemanticKITTI), which are things (1..8), and their names for reports.
struct ClassSet {
  int num_classes = 0;
  std::vector<bool> ignored;
  std::vector<bool> thing;
  std::vector<std::string> names;

  static ClassSet from(const LabelConfig& labels);
  bool included(int c) const { return !ignored[static_cast<std::size_t>(c)]; }
  bool isThing(int c) const { return thing[static_cast<std::size_t>(c)] && included(c); }
  // Included classes that are not things (9..19).
  bool isStuff(int c) const { return !thing[static_cast<std::size_t>(c)] && included(c); }
};

}  // namespace pls4d::metrics
