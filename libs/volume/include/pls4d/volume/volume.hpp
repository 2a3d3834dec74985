#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

#include "pls4d/alignment/aligned_scan.hpp"
#include "pls4d/core/ids.hpp"
#include "pls4d/core/pose.hpp"
#include "pls4d/volume/grid_subsample.hpp"

namespace pls4d::volume {

// A 4D volume: all valid points of the current scan followed by the points sampled from the
// past scans, in order of offset (points outside the validity range never join, see
// alignment::AlignedScan::valid). Structure of arrays, one entry per volume point; every point maps
// back to its raw point through (source_frame, source_index).
struct Volume {
  SequenceId sequence;
  std::vector<float> xyz;           // N x 3, origin-relative world coordinates (AlignedScan)
  std::vector<float> t;             // N: scan offset, 0 = current, 1..tau-1 older (not normalised)
  std::vector<float> z_sensor;      // N: z in the CURRENT scan's sensor frame (feature [1, z]), sensorHeights
  // N: the sensor's remission in 1/255 steps (remissionCode), so that the volume message carries
  // one byte a point and the services' network sees what the in-process one sees.
  std::vector<std::uint8_t> remission;
  Pose sensor_pose = Pose::Identity();  // the current scan's sensor to origin-relative world
  std::vector<FrameIndex> source_frame;     // N: frame the point comes from
  std::vector<std::uint32_t> source_index;  // N: index of the raw point in that frame
  std::vector<std::uint32_t> labels;        // N raw labels when every scan had them, else empty

  // Scans of the window, position = offset: frames[o] is the scan at offset o, and its points
  // are [scan_begin[o], scan_begin[o + 1]). An offset that was not sampled (stride) has an
  // empty range and is listed in skipped_offsets.
  std::vector<FrameIndex> frames;
  std::vector<std::size_t> scan_begin;  // frames.size() + 1
  std::vector<int> skipped_offsets;
  // Raw points of the current scan, its invalid ones included (0: all are in the volume).
  std::size_t current_scan_size = 0;

  std::size_t size() const { return t.size(); }
  std::size_t currentSize() const { return scan_begin.size() > 1 ? scan_begin[1] : 0; }
  // Raw points of the current scan: the size of its labels.
  std::size_t currentScanSize() const { return current_scan_size > 0 ? current_scan_size : currentSize(); }
};

// A remission (KITTI's 0..1, 0.01 steps) as the volume keeps it: clamped to [0, 1], 1/255 steps.
// NaN gives 0.
inline std::uint8_t remissionCode(float remission) {
  if (!(remission > 0.0f)) return 0;
  if (remission >= 1.0f) return 255;
  return static_cast<std::uint8_t>(remission * 255.0f + 0.5f);
}
inline float remissionValue(std::uint8_t code) { return static_cast<float>(code) * (1.0f / 255.0f); }

// Joint grid subsampling of a volume into the network input: voxel barycentres, features
// [z_sensor, t] averaged (2 per voxel), majority raw label when the volume has labels, and the
// raw-point <-> voxel maps so predictions go back to every volume point.
GridResult subsampleVolume(const Volume& volume, float voxel_size);

// Labels (or predicted ids) for every raw point of `scan` from the nearest volume point, given one
// label per volume point (e.g. voxel predictions taken back with point_to_voxel). This is how the
// stride strategy's skipped scans, and the unsampled points of past scans, get predictions
// (supplementary Sec. A). Invalid points of `scan` get 0. Throws pls4d::Error (kMismatch) when the labels do not match the
// volume, kInvalidArgument for an empty volume with a non-empty scan.
std::vector<std::uint32_t> labelsForScan(const Volume& volume, const std::vector<std::uint32_t>& volume_labels,
                                         const alignment::AlignedScan& scan);

}  // namespace pls4d::volume
