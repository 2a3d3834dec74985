#include "pls4d/render/line_chart.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "pls4d/core/error.hpp"
#include "pls4d/render/bar_chart.hpp"

namespace pls4d::render {
namespace {

bool anyInColumn(const LineChart& c, int x, Rgb colour) {
  for (int y = c.plot.y; y < c.plot.y + c.plot.height + 1; ++y)
    if (c.image.at(x, y) == colour) return true;
  return false;
}

TEST(LineChartTest, ARisingLineRunsFromTheBottomLeftToTheTopRightOfThePlot) {
  const auto c = renderLineChart({{"loss", {0, 5, 10}, {0.0, 0.5, 1.0}}}, {"t", "iteration", 200, 100, 1, false});
  EXPECT_EQ(c.x_min, 0);
  EXPECT_EQ(c.x_max, 10);
  EXPECT_EQ(c.y_min, 0);
  EXPECT_EQ(c.y_max, 1);
  const Rgb ink = seriesColor(0);
  EXPECT_EQ(c.image.at(c.plot.x + c.plot.width - 1, c.plot.y), ink);  // (10, 1): top right
  EXPECT_EQ(c.image.at(c.plot.x + c.plot.width / 2, c.plot.y + c.plot.height / 2), ink);
  EXPECT_NE(c.image.at(c.plot.x + c.plot.width - 1, c.plot.y + c.plot.height - 2), ink);  // not at the bottom right
  for (int x = c.plot.x; x < c.plot.x + c.plot.width; ++x) EXPECT_TRUE(anyInColumn(c, x, ink)) << x;
}

TEST(LineChartTest, ANonFiniteValueBreaksTheLineAndTwoSeriesHaveTwoColours) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto c = renderLineChart({{"a", {0, 1, 2, 3, 4}, {1, 1, nan, 1, 1}}, {"b", {0, 4}, {0, 0}}},
                                 {"", "", 400, 100, 1, false});
  const Rgb a = seriesColor(0), b = seriesColor(1);
  const int middle = c.plot.x + c.plot.width / 2;  // x = 2, the gap
  EXPECT_FALSE(anyInColumn(c, middle, a));
  EXPECT_TRUE(anyInColumn(c, c.plot.x + c.plot.width / 8, a));
  EXPECT_TRUE(anyInColumn(c, middle, b));
}

TEST(LineChartTest, ALogScaleSpansTheDecadesAndSkipsValuesAtOrBelowZero) {
  const auto c = renderLineChart({{"loss", {0, 1, 2, 3}, {100.0, 10.0, 1.0, 0.0}}}, {"", "", 300, 90, 1, true});
  EXPECT_DOUBLE_EQ(c.y_max, 2.0);
  EXPECT_DOUBLE_EQ(c.y_min, 0.0);
  EXPECT_EQ(c.x_max, 2);  // 0 has no logarithm: its point is left out, the range too
  const Rgb ink = seriesColor(0);
  const int middle = c.plot.x + (c.plot.width - 1) / 2;  // x = 1, value 10: half way up
  EXPECT_EQ(c.image.at(middle, c.plot.y + (c.plot.height - 1) / 2), ink);
  EXPECT_EQ(c.image.at(c.plot.x + c.plot.width - 1, c.plot.y + c.plot.height - 1), ink);  // (2, 1)
}

TEST(LineChartTest, RefusesWhatItCannotDraw) {
  EXPECT_THROW(renderLineChart({}), Error);
  EXPECT_THROW(renderLineChart({{"a", {0, 1}, {1}}}), Error);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(renderLineChart({{"a", {0, 1}, {nan, nan}}}), Error);
  EXPECT_THROW(renderLineChart({{"a", {0}, {1}}}, {"", "", 5, 100, 1, false}), Error);
  EXPECT_NO_THROW(renderLineChart({{"a", {3}, {7}}}));  // one point: a flat range, widened
}

}  // namespace
}  // namespace pls4d::render
