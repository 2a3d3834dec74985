#pragma once
// Line chart of curves over a shared x axis (a training's loss and validation scores against
// its iteration): one polyline per series, axes labelled with their ranges, a legend on top.
#include <string>
#include <vector>

#include "pls4d/render/image.hpp"

namespace pls4d::render {

struct LineSeries {
  std::string name;
  std::vector<double> x, y;  // the same length; a non-finite y breaks the line there
};

struct LineChartOptions {
  std::string title;
  std::string x_label;
  int plot_width_px = 640;
  int plot_height_px = 320;
  int text_scale = 2;
  bool log_y = false;  // losses span decades; values <= 0 then break the line like NaN
};

struct LineChart {
  Image image;
  Rect plot;                    // x_min at its left column, y_max at its top row
  double x_min = 0, x_max = 0;  // the ranges the axes show (the data's, widened if flat)
  double y_min = 0, y_max = 0;  // in log10 units when log_y
};

// Throws pls4d::Error (kInvalidArgument) when there is no series, a series' x and y differ in
// length, no point is finite, or the sizes are out of range.
LineChart renderLineChart(const std::vector<LineSeries>& series, const LineChartOptions& options = {});

}  // namespace pls4d::render
