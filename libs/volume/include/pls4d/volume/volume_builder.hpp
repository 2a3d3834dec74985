#pragma once
#include <cstdint>
#include <optional>
#include <vector>

#include "pls4d/core/ids.hpp"

#include "pls4d/alignment/aligned_scan.hpp"
#include "pls4d/volume/scan_predictions.hpp"
#include "pls4d/volume/volume.hpp"
#include "pls4d/volume/volume_options.hpp"

namespace pls4d::volume {

// One scan of the window, borrowed (the caller keeps the scans and predictions alive).
struct WindowScan {
  const alignment::AlignedScan* scan = nullptr;
  // Required for past scans (predictions made when they were current, or ground truth in
  // training); ignored for the current scan.
  const ScanPredictions* predictions = nullptr;
  // Optional raw labels (training, evaluation): copied into Volume::labels when every scan has them.
  const std::vector<std::uint32_t>* labels = nullptr;
};

// What a volume needs that does not depend on the newest past scan's predictions (its
// candidates, the counts per past scan, the samples of the older past scans): drawn while those
// predictions are on their way, so that the volume is finished soon after they arrive (the
// streaming sampler's feedback loop: VolumeBuilder::prepare).
struct PreparedVolume {
  FrameId current;
  std::vector<FrameIndex> frames;                      // the window it was prepared for, by offset
  std::vector<std::vector<std::uint32_t>> candidates;  // per past offset 1..m (index o-1)
  std::vector<std::size_t> counts;                     // per past offset
  std::vector<std::vector<std::uint32_t>> chosen;      // per past offset; offset 1's left empty
};

// Builds 4D volumes (paper Sec. 3.1, supplementary Sec. A).
class VolumeBuilder {
 public:
  // Throws pls4d::Error (kConfig) for invalid options.
  explicit VolumeBuilder(VolumeOptions options);

  // window[0] is the current scan, window[o] the scan o steps older (fewer than tau at the
  // start of a sequence). The current scan is taken whole; past points within `radius` of the
  // current sensor are sampled by the strategy. Throws pls4d::Error naming the frame for more
  // scans than tau, null scans, missing or mis-sized predictions (kMismatch), objectness outside
  // [0, 1] or non-finite (kInvalidArgument), scans of different sequences (kMismatch).
  // Deterministic: a past scan's sampling keys depend only on the seed and its frame, so a scan
  // gives the same (or nested) samples in every volume it joins.
  // With `prepared` (prepare() of the same window), only the newest past scan is sampled here;
  // the volume is the same as without. Throws pls4d::Error (kMismatch) when it was prepared for
  // another window.
  Volume build(const std::vector<WindowScan>& window, const PreparedVolume* prepared = nullptr) const;

  // The part of build() that needs no predictions of window[1], the newest past scan (its
  // predictions may be null; those of the older ones are required). nullopt where nothing can
  // be split off: training mode (counts follow every scan's things), the thing strategy (one
  // draw over all past scans), a window without past scans, or missing older predictions.
  std::optional<PreparedVolume> prepare(const std::vector<WindowScan>& window) const;

  // Number of points to draw from each past offset 1..m (index o-1), given the number of
  // candidates (within radius) and the base count (ratio x candidates, or ground-truth thing
  // points in training) of each. Importance: the base counts. Decay: the same total shared as
  // e^i / sum_j e^j with i = m + 1 - o (nearest scan largest). Stride: the same total shared
  // equally among odd offsets, 0 for even ones. Each count is capped at its candidates.
  // Not used by the thing strategy.
  std::vector<std::size_t> pastCounts(const std::vector<std::size_t>& candidates,
                                      const std::vector<std::size_t>& base) const;

  const VolumeOptions& options() const { return options_; }

 private:
  // Raw indices of each past scan's points within the radius of the current sensor.
  std::vector<std::vector<std::uint32_t>> candidates(const std::vector<WindowScan>& window) const;
  // pastCounts() of those candidates: base ratio x candidates, or in training the candidates
  // that are things (which reads every past scan's classes).
  std::vector<std::size_t> countsFor(const std::vector<WindowScan>& window,
                                     const std::vector<std::vector<std::uint32_t>>& candidates) const;
  // `count` of a past scan's candidates, weighted by objectness + offset (increasing order).
  std::vector<std::uint32_t> samplePast(const WindowScan& past, const std::vector<std::uint32_t>& candidates,
                                        std::size_t count) const;

  VolumeOptions options_;
};

}  // namespace pls4d::volume
