#pragma once
// The one place where the pipeline stages' library types meet the DDS message types, so that
// every service maps its message in and out exactly as the all-in-one runner passes objects
// (pls4d::pipeline::Pipeline): the conversions are lossless (float stays float), which is what
// makes the six-process chain give bit-identical predictions.
#include <cstdint>
#include <limits>
#include <vector>

#include "pls4d/alignment/aligned_scan.hpp"
#include "pls4d/alignment/alignment_options.hpp"
#include "pls4d/clustering/clustering_options.hpp"
#include "pls4d/core/label_config.hpp"
#include "pls4d/metrics/evaluator.hpp"
#include "pls4d/model/network_io.hpp"
#include "pls4d/pipeline/track_stage.hpp"
#include "pls4d/transport/messages.hpp"
#include "pls4d/volume/scan_predictions.hpp"
#include "pls4d/volume/volume.hpp"

namespace pls4d::service {

// A raw scan and its pose: returns the pose's validity range. Throws pls4d::Error naming the
// message and field when the two are not of the same frame (kMismatch), or the pose is no rigid
// motion, the origin not finite or the range not 0 <= min_range <= max_range (kFormat).
alignment::AlignmentOptions checkScanPose(const transport::RawScan& scan, const transport::ScanPose& pose);

// A raw scan and its pose -> the scan in the common frame, as Aligner::align moves it
// (alignment::transformScan, with the message's validity range); the stamp is the header's.
// Throws as checkScanPose.
alignment::AlignedScan toAlignedScan(const transport::RawScan& scan, const transport::ScanPose& pose);

// Volume <-> Volume4D. The message carries xyz, the window's frames and point counts per scan,
// the current scan's raw indices that are not in the volume, the past-scan points' indices and
// the current sensor pose; t, scan_begin, source_frame, source_index and the feature z_sensor
// (volume::sensorHeights, as the builder) are rebuilt.
// Labels are not carried (the oracle reads pls4d/ground_truth). toVolumeMessage throws
// pls4d::Error (kInvalidArgument) for a volume whose current-scan points are out of raw order.
transport::Volume4D toVolumeMessage(const volume::Volume& volume, transport::Header header);
// Throws pls4d::Error naming the field when array sizes disagree (kMismatch) or the pose is no
// rigid motion (kFormat).
volume::Volume toVolume(const transport::Volume4D& msg);

// The thing points that may seed a cluster, the only ones whose variance row the clustering
// reads: objectness >= min_objectness, and of the current scan when current_scan_only. The
// defaults take every thing point.
struct SeedCandidates {
  float min_objectness = -std::numeric_limits<float>::infinity();
  bool current_scan_only = false;
  // The clusterer's own rule, on the same value.
  bool holds(float objectness, bool in_current_scan) const {
    return clustering::isSeedCandidate(objectness, in_current_scan, min_objectness, current_scan_only);
  }
};
// clustering.yaml's seed_min_objectness and seeds_from_current_scan.
SeedCandidates seedCandidatesOf(const clustering::ClusteringOptions& options);

// Network outputs with the geometry the tracker reads, so that it needs only this one message:
// every point's class; objectness, positions and embedding rows for the predicted things only
// (TrackStage clusters nothing else), variance rows for the seed candidates of `seeds` only.
// Its predictions are the same as from the volume, for a tracker that seeds within `seeds`.
transport::NetworkOutput toOutputMessage(const volume::Volume& volume, const model::NetworkOutput& out,
                                         transport::Header header, const SeedCandidates& seeds = {});
// The volume back (the other points' positions 0, no z_sensor and labels) and the outputs, whose
// embedding and variance stay the thing rows alone (model::NetworkOutput::row names each point's);
// the other points' objectness is 0 and the rows of things that are no seed candidates NaN (the
// clustering refuses to read one). `reader`: the seeds the tracker draws, which must lie within
// the message's candidates. Throws pls4d::Error (kMismatch) naming the field.
volume::Volume toVolume(const transport::NetworkOutput& msg);
model::NetworkOutput toNetworkOutput(const transport::NetworkOutput& msg, const SeedCandidates& reader = {});

// The tracker's answer: semantic_class = the predicted learning class of each raw point (which
// the labels encode as learning_map_inv of it) and instance_id = the persistent id.
transport::LabelledScan toLabelledMessage(const pipeline::TrackOutput& out, transport::Header header);
// The sampler's feedback (class and objectness per raw point, pipeline::currentScanPredictions),
// on a topic of its own, sent by the inference worker as soon as the network is done.
// toPredictions throws pls4d::Error (kMismatch) naming the field.
transport::ScanFeedback toFeedbackMessage(const volume::ScanPredictions& predictions, transport::Header header);
volume::ScanPredictions toPredictions(const transport::ScanFeedback& msg);
// SemanticKITTI labels (raw semantic | instance << 16) of a LabelledScan message.
// Throws pls4d::Error (kMismatch) when the arrays differ in size.
std::vector<std::uint32_t> toRawLabels(const transport::LabelledScan& msg, const LabelConfig& labels);

// A scan the sampler skipped because the chain was behind the sensor (stage_services.yaml
// volume_sampler.max_backlog) still goes down the chain, marked, so that nothing downstream loses
// it silently: an empty Volume4D -> an empty NetworkOutput (no network pass) -> a LabelledScan of
// `scan_size` points, all label 0, no instance. Each carries skipped = true.
transport::Volume4D skippedVolumeMessage(transport::Header header, std::uint32_t scan_size);
transport::NetworkOutput skippedOutputMessage(const transport::Volume4D& skipped);
transport::LabelledScan skippedLabelledMessage(const transport::NetworkOutput& skipped);
// ... and to the sampler a feedback marked skipped (no predictions: its stand-ins stay).
transport::ScanFeedback skippedFeedbackMessage(const transport::Volume4D& skipped);

// The running metrics as the sink publishes them (pls4d/metrics): frames scored and named values
// (LSTQ, S_assoc, S_cls, IoU_things, IoU_stuff, PQ, mIoU, those the summary has).
transport::MetricsReport toMetricsMessage(const metrics::EvalSummary& summary, const transport::Header& header);

// Bytes of the per-point arrays of a message (what DDS moves per sample, headers aside).
std::size_t payloadBytes(const transport::Volume4D& m);
std::size_t payloadBytes(const transport::NetworkOutput& m);
std::size_t payloadBytes(const transport::LabelledScan& m);
std::size_t payloadBytes(const transport::ScanFeedback& m);

}  // namespace pls4d::service
