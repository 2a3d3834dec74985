#pragma once
// What training volumes sample their past scans by under past_scan_sampling: own_predictions
// (train_config.hpp): per frame of each training sequence, the network's objectness and class of
// the frame's points from the last training crop that held the frame as the current scan, and
// ground truth where none did yet. The inference chain's sampler likewise reads the predictions
// made when a scan was current. Torch-free.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "pls4d/volume/scan_predictions.hpp"
#include "pls4d/volume/volume.hpp"

namespace pls4d::model {

// One crop's outputs: row j is voxel crop[j] of the volume's grid.
struct CropPredictions {
  const std::vector<std::size_t>* crop = nullptr;
  const float* objectness = nullptr;             // per row
  const std::int64_t* learning_class = nullptr;  // per row, 0..19
};

class OwnPredictions {
 public:
  // A sequence's frames, starting from their ground truth. Returns the sequence's index.
  std::size_t addSequence(std::vector<volume::ScanPredictions> truth);
  const std::vector<volume::ScanPredictions>& frames(std::size_t sequence) const { return sequences_.at(sequence); }

  // The current scan's points of `volume` (built for `frame` of `sequence`) that lie in a voxel
  // of the crop take its prediction; the others keep theirs. Per point of the grid's input,
  // `origin` is its index in `volume` (a pasted point has none: any value >= volume.size()) and
  // `point_to_voxel` its voxel, of `voxels`. A non-finite objectness changes nothing.
  // Throws pls4d::Error (kInvalidArgument) naming the array whose size disagrees.
  void remember(std::size_t sequence, std::size_t frame, const volume::Volume& volume,
                const std::vector<std::uint32_t>& origin, const std::vector<std::uint32_t>& point_to_voxel,
                std::size_t voxels, const CropPredictions& crop);

 private:
  std::vector<std::vector<volume::ScanPredictions>> sequences_;
};

}  // namespace pls4d::model
