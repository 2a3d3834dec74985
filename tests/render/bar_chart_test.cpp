#include "pls4d/render/bar_chart.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "pls4d/core/error.hpp"
#include "pls4d/render/font.hpp"

namespace pls4d::render {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TEST(BarChartTest, BarHeightsFollowTheValues) {
  const auto chart = renderBarChart({"car", "road"}, {{"IoU", {1.0, 0.5}}, {"PQ", {kNaN, 0.25}}});
  const Rect& plot = chart.plot;
  ASSERT_EQ(chart.bars.size(), 2u);
  const Rect& full = chart.bars[0][0];
  EXPECT_EQ(full.height, plot.height);
  EXPECT_EQ(full.y, plot.y);
  EXPECT_TRUE(chart.bars[0][1].empty());  // undefined: no bar
  EXPECT_EQ(chart.bars[1][0].height, plot.height / 2);
  EXPECT_EQ(chart.bars[1][1].height, plot.height / 4);
  for (const auto& bars : chart.bars) {
    for (const auto& b : bars) {
      if (!b.empty()) {
        EXPECT_EQ(b.y + b.height, plot.y + plot.height);  // all stand on the axis
      }
    }
  }
}

TEST(BarChartTest, BarsAreInTheirSeriesColour) {
  const auto chart = renderBarChart({"car", "road"}, {{"IoU", {1.0, 0.5}}, {"PQ", {kNaN, 0.25}}});
  const Image& im = chart.image;
  for (std::size_t c = 0; c < 2; ++c) {
    for (std::size_t s = 0; s < 2; ++s) {
      const Rect& b = chart.bars[c][s];
      if (b.empty()) continue;
      EXPECT_EQ(im.at(b.x + b.width / 2, b.y + b.height / 2), seriesColor(s));
      EXPECT_EQ(im.at(b.x + b.width / 2, b.y + 1), seriesColor(s));
      EXPECT_NE(im.at(b.x + b.width / 2, b.y - 2), seriesColor(s));  // nothing above it
    }
  }
  EXPECT_NE(seriesColor(0), seriesColor(1));
  // Where the undefined bar would stand: no PQ colour.
  const Rect& iou = chart.bars[0][0];
  const int x = iou.x + iou.width + iou.width / 2;
  for (int y = chart.plot.y; y < chart.plot.y + chart.plot.height; ++y) EXPECT_NE(im.at(x, y), seriesColor(1)) << y;
}

TEST(BarChartTest, ValuesAreClampedToTheRange) {
  const auto chart = renderBarChart({"a", "b"}, {{"x", {1.5, -0.2}}});
  EXPECT_EQ(chart.bars[0][0].height, chart.plot.height);
  EXPECT_EQ(chart.bars[1][0].height, 0);
}

TEST(BarChartTest, ClassNamesAreWrittenUnderTheAxis) {
  const auto chart = renderBarChart({"motorcyclist"}, {{"IoU", {0.3}}});
  const Image& im = chart.image;
  const int below = chart.plot.y + chart.plot.height + 1;
  int ink = 0;
  for (int y = below; y < im.height(); ++y)
    for (int x = chart.plot.x; x < chart.plot.x + chart.plot.width; ++x) ink += im.at(x, y) != Rgb{255, 255, 255};
  EXPECT_GT(ink, 100);
  // The name is vertical: it reaches further down than a horizontal line of text would.
  EXPECT_GT(im.height() - below, textHeight(BarChartOptions{}.text_scale));
}

TEST(BarChartTest, MoreClassesMakeItWider) {
  const auto two = renderBarChart({"a", "b"}, {{"x", {0.1, 0.2}}});
  const auto four = renderBarChart({"a", "b", "c", "d"}, {{"x", {0.1, 0.2, 0.3, 0.4}}});
  EXPECT_EQ(four.plot.width, 2 * two.plot.width);
}

TEST(BarChartTest, BadInputThrows) {
  EXPECT_THROW(renderBarChart({}, {{"x", {}}}), Error);
  EXPECT_THROW(renderBarChart({"a"}, {}), Error);
  try {
    renderBarChart({"a", "b"}, {{"IoU", {0.5}}}, {"per class"});
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kInvalidArgument);
    EXPECT_NE(std::string(e.what()).find("series 'IoU' has 1 values for 2 categories"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace pls4d::render
