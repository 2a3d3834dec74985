#pragma once
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "pls4d/core/ids.hpp"

namespace pls4d::metrics_sink {

// What the sink has been given (each frame's ground truth and prediction, as .label files in
// its state folder), so that a restarted sink scores everything again from them and skips what
// it is sent twice. Its scores are sums over frames, so feeding the same frames again gives the
// same metrics. An empty folder keeps nothing.
class ScoredInputs {
 public:
  explicit ScoredInputs(std::filesystem::path folder) : folder_(std::move(folder)) {}

  bool enabled() const { return !folder_.empty(); }
  bool hasTruth(const SequenceId& sequence, FrameIndex frame) const;
  bool hasPrediction(const SequenceId& sequence, FrameIndex frame) const;
  // Each written atomically; throws pls4d::Error (kIo) naming the file.
  void addTruth(const SequenceId& sequence, FrameIndex frame, const std::vector<std::uint32_t>& labels) const;
  void addPrediction(const SequenceId& sequence, FrameIndex frame, const std::vector<std::uint32_t>& labels) const;

  // Everything kept, sequence by sequence and frame by frame; returns the sequence whose
  // prediction was kept last ("" when none).
  using Visit = std::function<void(const SequenceId&, FrameIndex, std::vector<std::uint32_t> labels)>;
  SequenceId replay(const Visit& truth, const Visit& prediction) const;

 private:
  std::filesystem::path file(const SequenceId& sequence, FrameIndex frame, const char* kind) const;
  std::filesystem::path folder_;
};

}  // namespace pls4d::metrics_sink
