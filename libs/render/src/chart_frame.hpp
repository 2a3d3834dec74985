#pragma once
// What the bar and line charts share: their colours, and the title with a legend of the series
// on one line under it.
#include <string>
#include <vector>

#include "pls4d/render/image.hpp"

namespace pls4d::render::detail {

inline constexpr Rgb kChartBackground{255, 255, 255};
inline constexpr Rgb kChartInk{30, 30, 30};
inline constexpr Rgb kChartGrid{225, 225, 225};

// Width of the legend of `names` at text scale s: per series a swatch, its name and a gap.
int legendWidth(const std::vector<std::string>& names, int s);

// The title (if any) at (pad, pad), and the legend at (pad, legend_y) in seriesColor order.
void drawTitleAndLegend(Image& image, const std::string& title, const std::vector<std::string>& names, int pad,
                        int legend_y, int s);

}  // namespace pls4d::render::detail
