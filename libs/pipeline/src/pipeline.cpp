#include "pls4d/pipeline/pipeline.hpp"

#include <chrono>

namespace pls4d::pipeline {
namespace {

double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

Pipeline::Pipeline(const PipelineOptions& options, LabelConfig labels, std::unique_ptr<InferenceBackend> backend)
    : labels_(std::move(labels)),
      aligner_(options.alignment),
      volumes_(options.volume),
      backend_(std::move(backend)),
      tracks_(options.clustering, options.tracking, labels_),
      needs_labels_(needsGroundTruth(options.backend)) {}

LabelledScan Pipeline::process(const kitti::Frame& frame, Pose* pose_in_origin) {
  StageTimings timings;
  timings.scan_points = frame.cloud.size();

  auto t0 = std::chrono::steady_clock::now();
  alignment::AlignedScan aligned = aligner_.align(frame.id, frame.cloud, frame.pose, frame.stamp);
  timings.align_ms = msSince(t0);
  if (pose_in_origin) *pose_in_origin = aligned.pose_in_origin;

  t0 = std::chrono::steady_clock::now();
  std::optional<std::vector<std::uint32_t>> labels;
  if (needs_labels_ && !frame.labels.empty()) labels = frame.labels;
  const volume::Volume volume = volumes_.build(std::move(aligned), std::move(labels));
  timings.volume_ms = msSince(t0);
  timings.volume_points = volume.size();

  t0 = std::chrono::steady_clock::now();
  const model::NetworkOutput outputs = backend_->infer(volume);
  timings.inference_ms = msSince(t0);

  t0 = std::chrono::steady_clock::now();
  TrackOutput out = tracks_.process(volume, outputs, frame.stamp);
  volumes_.setPredictions(frame.id, std::move(out.feedback));
  timings.track_ms = msSince(t0);

  out.scan.timings = timings;
  return std::move(out.scan);
}

}  // namespace pls4d::pipeline
