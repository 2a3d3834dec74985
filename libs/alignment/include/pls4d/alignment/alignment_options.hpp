#pragma once
#include <string>

namespace pls4d::alignment {

// Options of the alignment step; values live in config/volume.yaml, section `alignment`.
struct AlignmentOptions {
  // Largest accepted |R^T R - I| entry and |det R - 1| of a pose's rotation. KITTI's poses.txt
  // prints 6 significant digits, which leaves errors of a few 1e-6; 1e-4 accepts those and
  // rejects anything that is not a rotation.
  double rotation_tolerance = 1e-4;
};

// Reads section `alignment` of a YAML file (config/volume.yaml). Throws pls4d::Error (kIo,
// kConfig) naming the file and the field.
AlignmentOptions loadAlignmentOptions(const std::string& path);

}  // namespace pls4d::alignment
