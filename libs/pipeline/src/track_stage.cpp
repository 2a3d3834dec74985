#include "pls4d/pipeline/track_stage.hpp"

#include <algorithm>

#include "pls4d/core/error.hpp"
#include "pls4d/core/label_config.hpp"
#include "pls4d/pipeline/scan_feedback.hpp"

namespace pls4d::pipeline {

TrackStage::TrackStage(const clustering::ClusteringOptions& clustering, const tracking::TrackerOptions& tracking,
                       const LabelConfig& labels)
    : clusterer_(clustering), tracker_(tracking::CreateTracker(tracking, labels)) {}

TrackOutput TrackStage::process(const volume::Volume& volume, const model::NetworkOutput& outputs, double stamp) {
  const std::size_t n = volume.size();
  if (outputs.size() != n || outputs.semantic.size() != n) {
    throw Error(ErrorCode::kMismatch, "track stage",
                "network outputs for " + std::to_string(outputs.size()) + " points, volume has " + std::to_string(n));
  }
  // The clustering reads a row of each per thing point (a message from another network worker
  // may disagree): n rows, or with `row` the rows it names.
  const auto dim = static_cast<std::size_t>(std::max(outputs.embedding_dim, 0));
  std::size_t rows = n;
  if (!outputs.row.empty()) {
    if (outputs.row.size() != n)
      throw Error(ErrorCode::kMismatch, "track stage",
                  "rows named for " + std::to_string(outputs.row.size()) + " points, volume has " + std::to_string(n));
    rows = outputs.variance.size() / (dim + 4);
    for (std::size_t i = 0; i < n; ++i) {
      if (outputs.semantic[i] >= LabelConfig::kFirstThing && outputs.semantic[i] <= LabelConfig::kLastThing &&
          outputs.row[i] >= rows)
        throw Error(ErrorCode::kMismatch, "track stage",
                    "thing point " + std::to_string(i) + " names row " + std::to_string(outputs.row[i]) + " of " +
                        std::to_string(rows));
    }
  }
  if (outputs.embedding.size() != rows * dim || outputs.variance.size() != rows * (dim + 4)) {
    throw Error(ErrorCode::kMismatch, "track stage",
                "embedding of " + std::to_string(outputs.embedding.size()) + " and variance of " +
                    std::to_string(outputs.variance.size()) + " values for " + std::to_string(rows) +
                    " rows of embedding_dim " + std::to_string(dim) + " (expected rows x dim and rows x (dim + 4))");
  }
  clustering::ClusterInput in;
  in.num_points = n;
  in.xyz = volume.xyz.data();
  in.time = volume.t.data();
  in.embedding = outputs.embedding.data();
  in.embedding_dim = static_cast<std::size_t>(outputs.embedding_dim);
  in.variance = outputs.variance.data();
  in.objectness = outputs.objectness.data();
  in.semantic = outputs.semantic.data();
  in.row = outputs.row.empty() ? nullptr : outputs.row.data();
  const clustering::ClusterResult clusters = clusterer_.cluster(in);

  tracking::TrackerInput tin;
  tin.sequence = volume.sequence;
  tin.current_frame = volume.frames.at(0);
  tin.num_points = n;
  tin.source_frame = volume.source_frame.data();
  tin.source_index = volume.source_index.data();
  tin.instance = clusters.instance.data();
  tin.semantic = outputs.semantic.data();
  tin.xyz = volume.xyz.data();
  const tracking::TrackResult tracks = tracker_->track(tin);

  // The current scan's invalid points (currentScanSize() - currentSize()) get label 0,
  // objectness 0 and class 0.
  const std::size_t m = volume.currentScanSize();
  TrackOutput out;
  out.feedback = currentScanPredictions(volume, outputs);
  out.scan.id = {volume.sequence, tin.current_frame};
  out.scan.stamp = stamp;
  out.scan.invalid_points = m - volume.currentSize();
  out.scan.labels = tracking::scanLabels(tin, tracks, tin.current_frame, m);
  out.scan.objectness = out.feedback.objectness;
  return out;
}

}  // namespace pls4d::pipeline
