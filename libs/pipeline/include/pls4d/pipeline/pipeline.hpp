#pragma once
#include <memory>

#include "pls4d/alignment/aligner.hpp"
#include "pls4d/core/label_config.hpp"
#include "pls4d/kitti/sequence.hpp"
#include "pls4d/pipeline/inference_backend.hpp"
#include "pls4d/pipeline/labelled_scan.hpp"
#include "pls4d/pipeline/pipeline_options.hpp"
#include "pls4d/pipeline/track_stage.hpp"
#include "pls4d/pipeline/volume_stage.hpp"

namespace pls4d::pipeline {

// All stages chained in one process: align -> volume -> network -> cluster/track, with the
// tracker's predictions fed back into the sampler. The DDS services call the same stage
// objects one per process, so both give the same labels.
class Pipeline {
 public:
  // `backend`: CreateOracleBackend (oracle_backend.hpp) or, in binaries that run the network,
  // CreateInferenceBackend (network_backend.hpp).
  Pipeline(const PipelineOptions& options, LabelConfig labels, std::unique_ptr<InferenceBackend> backend);

  // Frames of a sequence in order; a new sequence resets the window and the tracks.
  // Frame labels are only read by the oracle backend. With `aligned`, also gives a copy of the
  // scan as aligned (for the public output, which needs its pose and world points).
  LabelledScan process(const kitti::Frame& frame, alignment::AlignedScan* aligned = nullptr);

  const LabelConfig& labels() const { return labels_; }

 private:
  LabelConfig labels_;
  alignment::Aligner aligner_;
  VolumeStage volumes_;
  std::unique_ptr<InferenceBackend> backend_;
  TrackStage tracks_;
  bool needs_labels_ = false;
};

}  // namespace pls4d::pipeline
