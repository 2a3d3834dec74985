#pragma once
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "pls4d/core/ids.hpp"
#include "pls4d/core/point_cloud.hpp"
#include "pls4d/core/pose.hpp"
#include "pls4d/kitti/files.hpp"

namespace pls4d::kitti {

// One frame, fully loaded.
struct Frame {
  FrameId id;
  PointCloud cloud;
  std::vector<std::uint32_t> labels;  // empty when the sequence has no labels
  Pose pose = Pose::Identity();       // LiDAR to world
  double stamp = 0.0;                 // seconds (times.txt), or frame / 10 Hz when absent
};

// A lazy SemanticKITTI sequence folder ROOT/sequences/NN: opening reads the small text files
// and lists the frames; scans and labels are read when asked for.
// Checked at open: frames numbered 0..N-1 without gaps (Error names the first missing frame),
// calib.txt with Tr, poses.txt (if present) with at least N lines, labels/ (if present) with the
// same frames as velodyne/.
class Sequence {
 public:
  static Sequence open(const std::filesystem::path& dir, const ScanReadOptions& scan_options = {});

  const SequenceId& id() const { return id_; }
  const std::filesystem::path& dir() const { return dir_; }
  std::size_t size() const { return num_frames_; }
  bool hasLabels() const { return has_labels_; }
  bool hasPoses() const { return !lidar_poses_.empty(); }

  PointCloud scan(std::size_t i) const;
  // Throws (kMismatch) when the count differs from the scan's.
  std::vector<std::uint32_t> labels(std::size_t i) const;
  // LiDAR pose in the world frame; throws when the sequence has no poses.txt.
  const Pose& pose(std::size_t i) const;
  const std::vector<Pose>& poses() const { return lidar_poses_; }
  // The poses the scans are aligned with. Without poses.txt the scans cannot be aligned:
  // pls4d::Error (kIo) naming DIR/poses.txt, unless `identity_allowed` (the user asked for a
  // static sensor), then one identity per frame.
  std::vector<Pose> posesForAlignment(bool identity_allowed) const;
  double stamp(std::size_t i) const;
  const Calibration& calibration() const { return calib_; }
  Frame frame(std::size_t i) const;

  std::filesystem::path scanPath(std::size_t i) const;
  std::filesystem::path labelPath(std::size_t i) const;

 private:
  SequenceId id_;
  std::filesystem::path dir_;
  std::size_t num_frames_ = 0;
  bool has_labels_ = false;
  Calibration calib_;
  std::vector<Pose> lidar_poses_;
  std::vector<double> times_;
  ScanReadOptions scan_options_;
};

// A SemanticKITTI root: ROOT/sequences/NN/...
class Dataset {
 public:
  explicit Dataset(std::filesystem::path root);  // throws if ROOT/sequences is missing

  const std::filesystem::path& root() const { return root_; }
  // Sequence folder names present, sorted ("00", "04", ...).
  std::vector<SequenceId> sequenceIds() const;
  Sequence sequence(const SequenceId& id) const;
  Sequence sequence(const SequenceId& id, const ScanReadOptions& scan_options) const;

 private:
  std::filesystem::path root_;
};

// Predictions as the official tools read them: ROOT/sequences/NN/predictions/NNNNNN.label.
std::filesystem::path predictionPath(const std::filesystem::path& root, const SequenceId& sequence,
                                     FrameIndex frame);
void writePrediction(const std::filesystem::path& root, const SequenceId& sequence, FrameIndex frame,
                     const std::vector<std::uint32_t>& labels);
std::vector<std::uint32_t> readPrediction(const std::filesystem::path& root, const SequenceId& sequence,
                                          FrameIndex frame, std::size_t expected_points);
// Readies ROOT for a new run's predictions, so that an earlier run's files never mix with them:
// a missing or empty ROOT is fine; a non-empty one is pls4d::Error (kIo) unless `overwrite`,
// which clears it first. Only a folder that holds nothing but run outputs (sequences/,
// metrics.json, metrics.txt) is cleared; anything else there is an error, not deleted.
void preparePredictionRoot(const std::filesystem::path& root, bool overwrite);

}  // namespace pls4d::kitti
