#pragma once
#include <memory>
#include <string>

#include "pls4d/clustering/clusterer.hpp"
#include "pls4d/core/label_config.hpp"
#include "pls4d/model/network_io.hpp"
#include "pls4d/pipeline/labelled_scan.hpp"
#include "pls4d/tracking/tracker_interface.hpp"
#include "pls4d/volume/scan_predictions.hpp"
#include "pls4d/volume/volume.hpp"

namespace pls4d::pipeline {

struct TrackOutput {
  LabelledScan scan;                  // the current scan, labelled (timings left to the caller)
  volume::ScanPredictions feedback;   // the current scan's predictions, for the sampler
};

// The clustering and track-id stage: clusters the volume's outputs in 4D, gives the instances
// persistent ids and labels the current scan.
class TrackStage {
 public:
  TrackStage(const clustering::ClusteringOptions& clustering, const tracking::TrackerOptions& tracking,
             const LabelConfig& labels);

  // Throws pls4d::Error (kMismatch) when outputs and volume differ in size.
  TrackOutput process(const volume::Volume& volume, const model::NetworkOutput& outputs, double stamp = 0.0);
  // The tracker's state (the clustering keeps none), for a service that must survive a crash.
  std::string saveState() const { return tracker_->saveState(); }
  void restoreState(const std::string& state) { tracker_->restoreState(state); }

 private:
  clustering::Clusterer clusterer_;
  std::unique_ptr<tracking::TrackerInterface> tracker_;
};

}  // namespace pls4d::pipeline
