#pragma once
// LiDAR-aware copy-paste of thing instances into training volumes (torch-free). An instance cut
// out of one training scan is pasted into another volume at the range and height its sensor saw
// it, turned about the sensor's vertical axis, so its visible side and point density stay those of
// a real return. It stands on ground, never inside another object, and stays put over the
// volume's scans, thinned in the past scans as the volume sampled their things; occlusion is
// applied both ways in each scan, from that scan's sensor, pasted instances included.
#include <cstddef>
#include <cstdint>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "pls4d/core/label_config.hpp"

namespace pls4d::model {

struct CopyPasteOptions {
  int max_instances = 0;          // per volume the trainer pastes a number drawn in [0, max]; 0 = off
  int min_points = 40;            // an instance enters the bank with at least this many points
  float max_range = 40.0f;        // m from its sensor
  int attempts = 10;              // placements tried per instance
  float azimuth_bin = 0.0035f;    // rad, about one HDL-64E azimuth step (2 pi / 2048 = 0.0031)
  float elevation_bin = 0.007f;   // rad, about its beam spacing (0.4 deg)
  float occlusion_margin = 0.3f;  // m a return must be behind another in its bin to be hidden
};

// One thing instance as its sensor saw it.
struct InstanceSample {
  std::vector<Eigen::Vector3f> points;  // in the frame of the sensor that saw it
  std::vector<float> objectness;        // ground-truth objectness per point
  std::vector<float> remission;         // per point, 0..1 (as volume::remissionValue gives it)
  std::uint32_t semantic = 0;           // raw semantic id
};

class InstanceBank {
 public:
  // Cuts out every thing instance of one scan (`n` world points of `stride` floats, x y z first,
  // then remission when stride >= 4; NaN = no position) with at least min_points points within max_range of the sensor, whose
  // pose (sensor to world) is `sensor_rotation`, `sensor_position`.
  void addScan(const float* xyz, std::size_t stride, std::size_t n, const std::uint32_t* labels,
               const float* objectness, const Eigen::Matrix3f& sensor_rotation, const Eigen::Vector3f& sensor_position,
               const LabelConfig& classes, const CopyPasteOptions& options);
  std::size_t size() const { return samples_.size(); }
  const InstanceSample& operator[](std::size_t i) const { return samples_[i]; }

 private:
  std::vector<InstanceSample> samples_;
};

// A training volume's points before grid subsampling.
struct VolumePoints {
  std::vector<float> xyz;             // 3 per point, origin-relative world
  static constexpr std::size_t kFeatures = 4;
  // kFeatures per point: z in the current sensor frame, scan offset t, objectness, remission (0..1)
  std::vector<float> features;
  std::vector<std::uint32_t> labels;  // raw
  // Optional (empty, or one per point): what each point was before pasting, e.g. its index in
  // the volume; pasteInstances keeps it in step and gives a pasted point kPasted.
  std::vector<std::uint32_t> origin;
  static constexpr std::uint32_t kPasted = 0xFFFFFFFFu;
  std::size_t size() const { return labels.size(); }
};

// Where the volume's scans were taken, and how densely their things were sampled.
struct VolumeSensors {
  std::vector<Eigen::Vector3f> positions;  // by scan offset t
  // Share of each scan's thing points the volume kept, by offset (1 for the current scan; the
  // training volume keeps only some of a past scan's points): pasted points are kept at that rate.
  std::vector<float> thing_keep_rate;
  Eigen::Matrix3f current_rotation = Eigen::Matrix3f::Identity();  // current sensor to world
};

// Tries to paste `count` random instances of `bank` into `volume` (new instance ids from 0xF000
// up, so none collides with the volume's own) and removes the points they hide. An instance
// that finds no place in options.attempts tries is left out. Returns how many were pasted.
int pasteInstances(VolumePoints& volume, const VolumeSensors& sensors, const InstanceBank& bank,
                   const LabelConfig& classes, const CopyPasteOptions& options, int count, std::mt19937_64& rng);

}  // namespace pls4d::model
