#include "pls4d/render/line_chart.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>

#include "chart_frame.hpp"
#include "pls4d/core/error.hpp"
#include "pls4d/render/bar_chart.hpp"  // seriesColor: the same colours as the bar charts
#include "pls4d/render/font.hpp"

namespace pls4d::render {
namespace {

constexpr Rgb kBackground = detail::kChartBackground;
constexpr Rgb kInk = detail::kChartInk;
constexpr Rgb kGrid = detail::kChartGrid;

// Whole numbers (iterations) in full, anything else with 3 significant digits.
std::string axisLabel(double v, bool log) {
  if (log) v = std::pow(10.0, v);
  char buf[32];
  if (std::abs(v) < 1e9 && v == std::round(v)) std::snprintf(buf, sizeof buf, "%.0f", v);
  else std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

// Bresenham, two pixels thick (the pixel below too), so that a curve reads at scale 1.
void line(Image& im, int x0, int y0, int x1, int y1, Rgb c) {
  const int dx = std::abs(x1 - x0), dy = -std::abs(y1 - y0);
  const int sx = x0 < x1 ? 1 : -1, sy = y0 < y1 ? 1 : -1;
  int err = dx + dy;
  for (;;) {
    im.set(x0, y0, c);
    im.set(x0, y0 + 1, c);
    if (x0 == x1 && y0 == y1) return;
    const int e2 = 2 * err;
    if (e2 >= dy) err += dy, x0 += sx;
    if (e2 <= dx) err += dx, y0 += sy;
  }
}

}  // namespace

LineChart renderLineChart(const std::vector<LineSeries>& series, const LineChartOptions& options) {
  const std::string where = "line chart" + (options.title.empty() ? std::string() : " '" + options.title + "'");
  if (series.empty()) throw Error(ErrorCode::kInvalidArgument, where, "needs at least one series");
  if (options.plot_width_px < 10 || options.plot_height_px < 10 || options.text_scale < 1 ||
      options.plot_width_px > 8000 || options.plot_height_px > 8000)
    throw Error(ErrorCode::kInvalidArgument, where, "plot width and height 10..8000, text scale >= 1");
  const auto value = [&](double y) {
    if (!options.log_y) return y;
    return y > 0 ? std::log10(y) : std::numeric_limits<double>::quiet_NaN();
  };
  LineChart chart;
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  for (const auto& s : series) {
    if (s.x.size() != s.y.size())
      throw Error(ErrorCode::kInvalidArgument, where,
                  "series '" + s.name + "' has " + std::to_string(s.x.size()) + " x and " + std::to_string(s.y.size()) +
                      " y values");
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      const double v = value(s.y[i]);
      if (!std::isfinite(s.x[i]) || !std::isfinite(v)) continue;
      x0 = std::min(x0, s.x[i]), x1 = std::max(x1, s.x[i]);
      y0 = std::min(y0, v), y1 = std::max(y1, v);
    }
  }
  if (!(x0 <= x1)) throw Error(ErrorCode::kInvalidArgument, where, "no finite point to draw");
  if (x1 == x0) x0 -= 0.5, x1 += 0.5;  // a single x: centred
  if (y1 == y0) y0 -= 0.5, y1 += 0.5;
  chart.x_min = x0, chart.x_max = x1, chart.y_min = y0, chart.y_max = y1;

  const int s = options.text_scale, th = textHeight(s), pad = 4 * s + 4;
  const std::string y_top = axisLabel(y1, options.log_y), y_bottom = axisLabel(y0, options.log_y);
  const std::string x_left = axisLabel(x0, false), x_right = axisLabel(x1, false);
  Rect& plot = chart.plot;
  plot.x = pad + std::max(textWidth(y_top, s), textWidth(y_bottom, s)) + 2 * s + 4;
  plot.width = options.plot_width_px;
  plot.height = options.plot_height_px;
  std::vector<std::string> names;
  for (const auto& se : series) names.push_back(se.name);
  const int legend_w = detail::legendWidth(names, s);
  const int title_h = options.title.empty() ? 0 : th + pad;
  const int legend_y = pad + title_h;
  plot.y = legend_y + th + pad + th / 2;
  const int width = std::max(plot.x + plot.width + pad + textWidth(x_right, s) / 2,
                             pad + std::max(legend_w, textWidth(options.title, s)) + pad);
  const int ticks_y = plot.y + plot.height + 2 * s + 2;
  const int height = ticks_y + th + (options.x_label.empty() ? 0 : th + s) + pad;
  chart.image = Image(width, height, kBackground);
  Image& im = chart.image;

  detail::drawTitleAndLegend(im, options.title, names, pad, legend_y, s);
  // Grid in quarters; the range's ends labelled on both axes.
  for (int q = 0; q <= 4; ++q) {
    im.fillRect({plot.x, plot.y + (plot.height - 1) * q / 4, plot.width, 1}, q == 4 ? kInk : kGrid);
    im.fillRect({plot.x + (plot.width - 1) * q / 4, plot.y, 1, plot.height}, q == 0 ? kInk : kGrid);
  }
  drawText(im, plot.x - 2 * s - 4 - textWidth(y_top, s), plot.y - th / 2, y_top, {kInk, s, std::nullopt});
  drawText(im, plot.x - 2 * s - 4 - textWidth(y_bottom, s), plot.y + plot.height - 1 - th / 2, y_bottom,
           {kInk, s, std::nullopt});
  drawText(im, plot.x, ticks_y, x_left, {kInk, s, std::nullopt});
  drawText(im, plot.x + plot.width - textWidth(x_right, s), ticks_y, x_right, {kInk, s, std::nullopt});
  if (!options.x_label.empty())
    drawText(im, plot.x + (plot.width - textWidth(options.x_label, s)) / 2, ticks_y + th + s, options.x_label,
             {kInk, s, std::nullopt});

  const auto px = [&](double x) { return plot.x + static_cast<int>(std::lround((x - x0) / (x1 - x0) * (plot.width - 1))); };
  const auto py = [&](double v) {
    return plot.y + plot.height - 1 - static_cast<int>(std::lround((v - y0) / (y1 - y0) * (plot.height - 1)));
  };
  for (std::size_t k = 0; k < series.size(); ++k) {
    const auto& se = series[k];
    bool have = false;
    int ax = 0, ay = 0;
    for (std::size_t i = 0; i < se.x.size(); ++i) {
      const double v = value(se.y[i]);
      if (!std::isfinite(se.x[i]) || !std::isfinite(v)) {
        have = false;  // a gap: the line breaks
        continue;
      }
      const int bx = px(se.x[i]), by = py(v);
      if (have) line(im, ax, ay, bx, by, seriesColor(k));
      else im.fillRect({bx - s, by - s, 2 * s + 1, 2 * s + 1}, seriesColor(k));  // a lone point shows
      ax = bx, ay = by, have = true;
    }
  }
  return chart;
}

}  // namespace pls4d::render
