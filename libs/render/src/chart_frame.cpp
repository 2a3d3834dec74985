#include "chart_frame.hpp"

#include <optional>

#include "pls4d/render/bar_chart.hpp"
#include "pls4d/render/font.hpp"

namespace pls4d::render::detail {

int legendWidth(const std::vector<std::string>& names, int s) {
  int w = 0;
  for (const auto& n : names) w += textHeight(s) + s + 2 + textWidth(n, s) + 4 * s;
  return w;
}

void drawTitleAndLegend(Image& image, const std::string& title, const std::vector<std::string>& names, int pad,
                        int legend_y, int s) {
  if (!title.empty()) drawText(image, pad, pad, title, {kChartInk, s, std::nullopt});
  const int swatch = textHeight(s);
  int x = pad;
  for (std::size_t k = 0; k < names.size(); ++k) {
    image.fillRect({x, legend_y, swatch, swatch}, seriesColor(k));
    drawText(image, x + swatch + s + 2, legend_y, names[k], {kChartInk, s, std::nullopt});
    x += swatch + s + 2 + textWidth(names[k], s) + 4 * s;
  }
}

}  // namespace pls4d::render::detail
