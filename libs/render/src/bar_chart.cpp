#include "pls4d/render/bar_chart.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "chart_frame.hpp"
#include "pls4d/core/error.hpp"
#include "pls4d/render/font.hpp"

namespace pls4d::render {
namespace {

constexpr Rgb kBackground = detail::kChartBackground;
constexpr Rgb kInk = detail::kChartInk;
constexpr Rgb kGrid = detail::kChartGrid;
// Colour-blind-safe (Okabe-Ito), dark enough on white.
constexpr Rgb kPalette[] = {{0, 114, 178}, {230, 159, 0}, {0, 158, 115}, {204, 121, 167}, {213, 94, 0}, {86, 180, 233}};

}  // namespace

Rgb seriesColor(std::size_t series) { return kPalette[series % (sizeof kPalette / sizeof kPalette[0])]; }

BarChart renderBarChart(const std::vector<std::string>& categories, const std::vector<BarSeries>& series,
                        const BarChartOptions& options) {
  const std::string where = "bar chart" + (options.title.empty() ? std::string() : " '" + options.title + "'");
  if (categories.empty() || series.empty()) {
    throw Error(ErrorCode::kInvalidArgument, where, "needs at least one category and one series");
  }
  for (const auto& s : series) {
    if (s.values.size() != categories.size()) {
      throw Error(ErrorCode::kInvalidArgument, where,
                  "series '" + s.name + "' has " + std::to_string(s.values.size()) + " values for " +
                      std::to_string(categories.size()) + " categories");
    }
  }
  if (options.plot_height_px < 10 || options.bar_width_px < 1 || options.group_gap_px < 0 || options.text_scale < 1) {
    throw Error(ErrorCode::kInvalidArgument, where, "plot height >= 10, bar width >= 1, gap >= 0, text scale >= 1");
  }
  const int s = options.text_scale, th = textHeight(s), pad = 4 * s + 4;
  const int ns = static_cast<int>(series.size()), nc = static_cast<int>(categories.size());
  const int group = ns * options.bar_width_px + options.group_gap_px;

  int longest = 0;
  for (const auto& c : categories) longest = std::max(longest, textWidth(c, s));
  const int axis_label_w = textWidth("100%", s);
  BarChart chart;
  Rect& plot = chart.plot;
  plot.x = pad + axis_label_w + 2 * s + 4;
  plot.width = nc * group;
  plot.height = options.plot_height_px;

  // Legend entries: swatch, name; on one line above the plot, under the title.
  std::vector<std::string> names;
  for (const auto& se : series) names.push_back(se.name);
  const int legend_w = detail::legendWidth(names, s);
  const int width = std::max(plot.x + plot.width + pad, pad + std::max(legend_w, textWidth(options.title, s)) + pad);
  const int title_h = options.title.empty() ? 0 : th + pad;
  const int legend_y = pad + title_h;
  plot.y = legend_y + th + pad + th / 2;  // half a line more: the "100%" label is centred on the top row
  const int names_y = plot.y + plot.height + 2 * s + 2;
  const int height = names_y + longest + pad;
  chart.image = Image(width, height, kBackground);
  Image& im = chart.image;

  detail::drawTitleAndLegend(im, options.title, names, pad, legend_y, s);

  // Grid every 20%, labelled at the left.
  for (int pct = 0; pct <= 100; pct += 20) {
    const int y = plot.y + plot.height - 1 - static_cast<int>(std::lround((plot.height - 1) * pct / 100.0));
    im.fillRect({plot.x, y, plot.width, 1}, pct == 0 ? kInk : kGrid);
    const std::string label = std::to_string(pct) + "%";
    drawText(im, plot.x - 2 * s - 4 - textWidth(label, s), y - th / 2, label, {kInk, s, std::nullopt});
  }
  im.fillRect({plot.x - 1, plot.y, 1, plot.height}, kInk);

  chart.bars.assign(categories.size(), std::vector<Rect>(series.size()));
  for (int c = 0; c < nc; ++c) {
    const int gx = plot.x + c * group + options.group_gap_px / 2;
    for (int k = 0; k < ns; ++k) {
      const double v = series[static_cast<std::size_t>(k)].values[static_cast<std::size_t>(c)];
      if (!std::isfinite(v)) continue;
      const int h = static_cast<int>(std::lround(std::clamp(v, 0.0, 1.0) * plot.height));
      const Rect bar{gx + k * options.bar_width_px, plot.y + plot.height - h, options.bar_width_px, h};
      // A 2-pixel stub under short bars, so that a defined 0 differs from an undefined value.
      im.fillRect({bar.x, plot.y + plot.height - std::max(h, 2), bar.width, std::max(h, 2)},
                  seriesColor(static_cast<std::size_t>(k)));
      chart.bars[static_cast<std::size_t>(c)][static_cast<std::size_t>(k)] = bar;
    }
    // The name reads upwards and ends just under the axis, centred under its group.
    const std::string& name = categories[static_cast<std::size_t>(c)];
    drawTextUp(im, plot.x + c * group + (group - th) / 2, names_y + textWidth(name, s), name, {kInk, s, std::nullopt});
  }
  return chart;
}

}  // namespace pls4d::render
