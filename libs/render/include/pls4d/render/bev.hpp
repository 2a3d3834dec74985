#pragma once
// Bird's-eye view of one labelled scan: points seen from above in the sensor frame (x forward =
// up the image, y left = left), coloured as pls4d::interop::labelColorRgb says (stuff: the dev
// kit's color_map; each thing instance its own colour), each instance's id beside it.
#include <cstdint>
#include <optional>
#include <vector>

#include "pls4d/core/label_config.hpp"
#include "pls4d/core/point_cloud.hpp"
#include "pls4d/render/image.hpp"

namespace pls4d::render {

// Where an instance's id is written. Above it by default: centred on a small or far object,
// the text would hide the object it names.
enum class IdPlacement {
  kAbove,     // centred on the centroid's column, just above the instance's points (below them at the top edge)
  kCentroid,  // centred on the centroid
};

struct BevOptions {
  double extent_m = 50.0;       // the square [-extent, extent]^2 around the sensor
  double resolution_m = 0.1;    // metres per pixel
  int point_size_px = 2;        // a point is a square this wide (real scans thin out with range)
  int thing_point_size_px = 3;  // larger for thing instances: a far pedestrian is a few points
  double ring_step_m = 10.0;    // range rings every this many metres, labelled; 0: none
  bool instance_ids = true;     // each thing instance's id, white on a black outline
  IdPlacement id_placement = IdPlacement::kAbove;
  int id_text_scale = 2;
  Rgb background{18, 18, 22};  // near black: the dev kit and instance colours are made for black
  Rgb ring{70, 70, 80};
  Rgb ring_text{130, 130, 145};
};

// Pixels of the view; the sensor is at the centre.
class BevGrid {
 public:
  // Throws pls4d::Error (kInvalidArgument) unless extent and resolution are positive and finite
  // and the image is at most 8192 pixels wide.
  BevGrid(double extent_m, double resolution_m);
  int size() const { return size_; }  // width = height
  double resolution() const { return resolution_m_; }
  // Pixel (column, row) of a point, or nullopt outside the view (or not finite).
  std::optional<std::pair<int, int>> pixelOf(double x, double y) const;

 private:
  double extent_m_, resolution_m_;
  int size_;
};

// Throws pls4d::Error (kMismatch) when `labels` (raw id | instance << 16, as in .label files)
// does not have one value per point, (kInvalidArgument) for bad options.
Image renderBev(const PointCloud& cloud, const std::vector<std::uint32_t>& labels, const LabelConfig& config,
                const BevOptions& options = {});

}  // namespace pls4d::render
