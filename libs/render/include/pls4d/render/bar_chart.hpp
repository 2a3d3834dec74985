#pragma once
// Grouped bar chart of per-class figures in 0..1 (IoU, S_assoc, PQ, ...): one group of bars per
// class, one bar per series, class names turned up under the axis, a legend over the plot.
#include <string>
#include <vector>

#include "pls4d/render/image.hpp"

namespace pls4d::render {

struct BarSeries {
  std::string name;
  std::vector<double> values;  // one per category, clamped to 0..1; NaN: undefined, no bar (a
                               // defined 0 shows as a 2-pixel stub)
};

struct BarChartOptions {
  std::string title;
  int plot_height_px = 360;  // the 0..1 range
  int bar_width_px = 10;
  int group_gap_px = 14;
  int text_scale = 2;
};

struct BarChart {
  Image image;
  Rect plot;                            // value 1 at its top row, 0 just below its bottom row
  std::vector<std::vector<Rect>> bars;  // [category][series]; empty where the value is undefined
};

// Series colours, in order (repeating after the last).
Rgb seriesColor(std::size_t series);

// Throws pls4d::Error (kInvalidArgument) when there is no category or no series, or a series
// has not one value per category.
BarChart renderBarChart(const std::vector<std::string>& categories, const std::vector<BarSeries>& series,
                        const BarChartOptions& options = {});

}  // namespace pls4d::render
