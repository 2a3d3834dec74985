#pragma once
#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "pls4d/core/label_config.hpp"
#include "pls4d/synth/scene.hpp"

namespace pls4d::synth {

// What a generated dataset contains, for the CLI's report and for tests.
struct SynthSummary {
  std::size_t sequences = 0;
  std::size_t frames = 0;
  std::size_t points_min = 0, points_median = 0, points_max = 0;
  std::vector<std::uint64_t> class_points;  // per learning class
  // Things seen in at least one frame, per learning class: {parked, moving}.
  std::map<int, std::array<std::size_t, 2>> instances;
  double seconds = 0.0;

  std::string format(const LabelConfig& labels) const;
};

// Accumulates frames into a summary.
class SummaryBuilder {
 public:
  explicit SummaryBuilder(const LabelConfig& labels);
  void beginSequence(const std::vector<ObjectInfo>& objects);
  void addFrame(const std::vector<std::uint32_t>& labels);
  void endSequence();
  SynthSummary finish(double seconds);

 private:
  const LabelConfig& labels_;
  SynthSummary summary_;
  std::vector<std::size_t> points_;
  std::vector<ObjectInfo> objects_;
  std::vector<bool> seen_;
};

}  // namespace pls4d::synth
