#pragma once
#include <string>

namespace pls4d::alignment {

// Options of the alignment step; values live in config/volume.yaml, section `alignment`.
struct AlignmentOptions {
  // Largest accepted |R^T R - I| entry and |det R - 1| of a pose's rotation. KITTI's poses.txt
  // prints 6 significant digits, which leaves errors of a few 1e-6; 1e-4 accepts those and
  // rejects anything that is not a rotation.
  double rotation_tolerance = 1e-4;
  // The validity range of a point: its distance from the sensor, in the sensor frame. A point
  // outside [min_range, max_range] (or not finite) is dropped: it gets no position in the
  // common frame and label 0 (unlabeled). The defaults fit an HDL-64E (SemanticKITTI's
  // sensor: returns from about 0.9 m to its specified 120 m); a zeroed point (0, 0, 0) is out.
  double min_range = 0.9;
  double max_range = 120.0;
};

// Reads section `alignment` of a YAML file (config/volume.yaml). Throws pls4d::Error (kIo,
// kConfig) naming the file and the field.
AlignmentOptions loadAlignmentOptions(const std::string& path);

}  // namespace pls4d::alignment
