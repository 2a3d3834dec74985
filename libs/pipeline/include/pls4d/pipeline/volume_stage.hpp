#pragma once
#include <cstdint>
#include <deque>
#include <optional>
#include <vector>

#include "pls4d/alignment/aligned_scan.hpp"
#include "pls4d/volume/scan_predictions.hpp"
#include "pls4d/volume/volume.hpp"
#include "pls4d/volume/volume_builder.hpp"

namespace pls4d::pipeline {

// The sampler stage: keeps the last tau - 1 aligned scans of the sequence and, fed back by the
// tracker stage, the predictions made for them; builds the 4D volume of each new scan.
// Every past scan of the window joins the volume. One whose predictions are not in yet (the
// chain is behind the sensor) is sampled by stand-ins (VolumeOptions::missing_predictions:
// those of the nearest scan in time that has predictions, or uniform), so a late prediction
// neither stalls the stream nor cuts the window: the volume keeps its tau scans.
class VolumeStage {
 public:
  explicit VolumeStage(const volume::VolumeOptions& options);

  // The volume of `current` (a new sequence, or a frame not following the last one, clears the
  // window); `current` is kept for later volumes. Labels, when given, go into Volume::labels.
  volume::Volume build(alignment::AlignedScan current, std::optional<std::vector<std::uint32_t>> labels = {});
  // build() in two steps, for a sampler that waits for the newest past scan's predictions:
  // place() puts `current` into the window and, when only those predictions are missing, draws
  // the rest of its volume already (VolumeBuilder::prepare); buildPlaced() then builds the
  // volume of the scan placed last, the same volume build() gives.
  void place(alignment::AlignedScan current, std::optional<std::vector<std::uint32_t>> labels = {});
  volume::Volume buildPlaced();
  // Whether the last place() could draw ahead (for tests and logs).
  bool prepared() const { return prepared_.has_value(); }
  // Keeps `scan` in the window as build() does, without building its volume: a restarted
  // sampler gets back the scans it had already sent volumes for. A scan no newer than the
  // window's newest of its sequence (sent again after an upstream restart) changes nothing.
  void remember(alignment::AlignedScan scan);
  // Feedback: what was predicted for `frame` (per raw point). Predictions that arrive before
  // their scan (a restarted sampler is sent both again, in any order) are kept until it comes,
  // for the last tau frames; those of frames no longer kept are ignored.
  void setPredictions(const FrameId& frame, volume::ScanPredictions predictions);
  bool hasPredictions(const FrameId& frame) const;
  // Past scans of the last build() that were sampled by stand-ins (their predictions were late).
  std::size_t lastStandIns() const { return last_stand_ins_; }
  const volume::VolumeOptions& options() const { return builder_.options(); }

 private:
  struct Entry {
    alignment::AlignedScan scan;
    std::optional<std::vector<std::uint32_t>> labels;
    std::optional<volume::ScanPredictions> predictions;
  };
  volume::VolumeBuilder builder_;
  void push(alignment::AlignedScan scan, std::optional<std::vector<std::uint32_t>> labels);
  volume::ScanPredictions standIn(std::size_t offset) const;

  std::deque<Entry> window_;  // front = newest
  std::deque<std::pair<FrameId, volume::ScanPredictions>> early_;  // predictions before their scan
  std::size_t last_stand_ins_ = 0;
  std::optional<volume::PreparedVolume> prepared_;  // of the window's front, while it is valid
};

}  // namespace pls4d::pipeline
