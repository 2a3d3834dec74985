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
  // Frame labels are only read by the oracle backend. With `pose_in_origin`, also gives the
  // scan's sensor pose in the sequence's common frame (for the public output).
  LabelledScan process(const kitti::Frame& frame, Pose* pose_in_origin = nullptr);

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
