#pragma once
#include <cstdint>
#include <filesystem>
#include <vector>

#include "pls4d/core/ids.hpp"
#include "pls4d/kitti/sequence.hpp"
#include "pls4d/synth/lidar.hpp"
#include "pls4d/synth/scene.hpp"
#include "pls4d/synth/summary.hpp"
#include "pls4d/synth/synth_options.hpp"

namespace pls4d::synth {

// A whole synthetic sequence in memory, as the kitti readers would return it.
struct GeneratedSequence {
  SequenceId id;
  std::vector<kitti::Frame> frames;  // pose: LiDAR to world (= LiDAR frame 0), as Sequence::pose
  kitti::Calibration calibration;
  std::vector<ObjectInfo> objects;   // every thing of the scene, index + 1 = instance id
};

// Frames one at a time (a long sequence need not fit in memory). Deterministic: frame i
// depends only on the options (seed included), not on the order frames are asked for.
class SequenceGenerator {
 public:
  explicit SequenceGenerator(const SynthOptions& options, SequenceId id = "00");

  std::size_t size() const { return static_cast<std::size_t>(options_.frames); }
  // With `scan_out`, also the simulator's raw output (per-point primitive index and ray).
  kitti::Frame frame(std::size_t i, Scan* scan_out = nullptr);
  double time(std::size_t i) const { return static_cast<double>(i) / options_.sensor.rate_hz; }

  const kitti::Calibration& calibration() const { return calibration_; }
  const Scene& scene() const { return scene_; }
  const SynthOptions& options() const { return options_; }
  const SequenceId& id() const { return id_; }
  // Scene-world pose of the sensor at frame 0 (Frame::pose is relative to it).
  const Pose& sceneOrigin() const { return origin_; }

 private:
  SynthOptions options_;
  SequenceId id_;
  Scene scene_;
  LidarSimulator lidar_;
  kitti::Calibration calibration_;
  Pose origin_;
};

GeneratedSequence generateSequence(const SynthOptions& options, const SequenceId& id = "00");

// Writes ROOT/sequences/<id>/{velodyne,labels}/NNNNNN.{bin,label}, poses.txt (camera-0 poses
// P_i = Tr L_i inv(Tr)), calib.txt, times.txt.
void writeSequence(const std::filesystem::path& root, const GeneratedSequence& sequence);

// Generates and writes `num_sequences` sequences "00", "01", ...; sequence i uses seed
// options.seed + i. Streams frame by frame, logs a progress line every few seconds.
SynthSummary writeDataset(const std::filesystem::path& root, const SynthOptions& options, int num_sequences);

}  // namespace pls4d::synth
