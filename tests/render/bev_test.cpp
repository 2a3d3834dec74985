#include "pls4d/render/bev.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "pls4d/core/error.hpp"
#include "pls4d/core/label_config.hpp"
#include "pls4d/interop/label_colors.hpp"
#include "pls4d/render/font.hpp"

namespace pls4d::render {
namespace {

constexpr std::uint32_t kRoad = 40, kCar = 10;

std::uint32_t label(std::uint32_t raw, std::uint32_t instance = 0) { return raw | (instance << 16); }

// No rings, no ids, one pixel per point: only the points (and the ego outline at the centre).
BevOptions bare() {
  BevOptions o;
  o.extent_m = 50.0;
  o.resolution_m = 0.1;
  o.point_size_px = 1;
  o.ring_step_m = 0.0;
  o.instance_ids = false;
  return o;
}

class BevTest : public ::testing::Test {
 protected:
  LabelConfig config_ = LabelConfig::loadDefault();
};

TEST_F(BevTest, GridPutsForwardUpAndLeftLeft) {
  const BevGrid grid(50.0, 0.1);
  EXPECT_EQ(grid.size(), 1000);
  EXPECT_EQ(grid.pixelOf(0.0, 0.0), (std::pair{500, 500}));
  EXPECT_EQ(grid.pixelOf(10.05, -5.05), (std::pair{550, 399}));  // 10 m ahead: up; 5 m right: right
  EXPECT_EQ(grid.pixelOf(49.99, 49.99), (std::pair{0, 0}));
  EXPECT_FALSE(grid.pixelOf(50.01, 0.0));
  EXPECT_FALSE(grid.pixelOf(0.0, -50.0));
  EXPECT_FALSE(grid.pixelOf(std::nan(""), 0.0));
  EXPECT_THROW(BevGrid(0.0, 0.1), Error);
  EXPECT_THROW(BevGrid(50.0, -1.0), Error);
  EXPECT_THROW(BevGrid(1000.0, 0.01), Error);  // 200000 pixels wide
}

TEST_F(BevTest, APointOfAKnownClassLandsOnItsPixelInItsColour) {
  PointCloud cloud;
  cloud.push_back(10.05f, -5.05f, 0.0f, 0.5f);
  const Image im = renderBev(cloud, {label(kRoad)}, config_, bare());
  ASSERT_EQ(im.width(), 1000);
  ASSERT_EQ(im.height(), 1000);
  const Rgb road = Rgb::fromHex(interop::labelColorRgb(kRoad, config_));
  EXPECT_EQ(road, (Rgb{255, 0, 255}));  // the dev kit's road
  EXPECT_EQ(im.at(550, 399), road);
  EXPECT_EQ(im.at(551, 399), bare().background);
  EXPECT_EQ(im.at(550, 400), bare().background);
}

TEST_F(BevTest, PointSizeGrowsTheSquare) {
  PointCloud cloud;
  cloud.push_back(10.05f, -5.05f, 0.0f, 0.5f);
  BevOptions o = bare();
  o.point_size_px = 3;
  const Image im = renderBev(cloud, {label(kRoad)}, config_, o);
  const Rgb road = Rgb::fromHex(interop::labelColorRgb(kRoad, config_));
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx) EXPECT_EQ(im.at(550 + dx, 399 + dy), road);
  EXPECT_EQ(im.at(552, 399), o.background);
}

TEST_F(BevTest, InstancesHaveTheirOwnColourAndLieOverStuff) {
  PointCloud cloud;
  cloud.push_back(20.05f, 0.05f, -1.0f, 0.5f);  // car 7, below
  cloud.push_back(20.05f, 0.05f, 3.0f, 0.5f);   // road, above it on the same pixel
  cloud.push_back(30.05f, 0.05f, 0.0f, 0.5f);   // car 8
  const Image im = renderBev(cloud, {label(kCar, 7), label(kRoad), label(kCar, 8)}, config_, bare());
  const auto p7 = *BevGrid(50.0, 0.1).pixelOf(20.05, 0.05);
  const auto p8 = *BevGrid(50.0, 0.1).pixelOf(30.05, 0.05);
  EXPECT_EQ(im.at(p7.first, p7.second), Rgb::fromHex(interop::instanceColorRgb(7)));
  EXPECT_EQ(im.at(p7.first + 1, p7.second + 1), Rgb::fromHex(interop::instanceColorRgb(7)));  // 3 px wide
  EXPECT_EQ(im.at(p8.first, p8.second), Rgb::fromHex(interop::instanceColorRgb(8)));
  EXPECT_NE(interop::instanceColorRgb(7), interop::instanceColorRgb(8));
}

TEST_F(BevTest, HigherStuffHidesLowerStuff) {
  PointCloud cloud;
  cloud.push_back(20.05f, 0.05f, 2.0f, 0.5f);  // building, above
  cloud.push_back(20.05f, 0.05f, 0.0f, 0.5f);  // road, drawn later but below
  const Image im = renderBev(cloud, {label(50), label(kRoad)}, config_, bare());
  const auto p = *BevGrid(50.0, 0.1).pixelOf(20.05, 0.05);
  EXPECT_EQ(im.at(p.first, p.second), Rgb::fromHex(interop::labelColorRgb(50, config_)));
}

// Car 42: nine points around (19.05, 10.05), 1 m apart.
PointCloud carPoints(std::vector<std::uint32_t>& labels) {
  PointCloud cloud;
  for (int i = 0; i < 9; ++i) {
    cloud.push_back(18.05f + static_cast<float>(i % 3), 9.05f + static_cast<float>(i / 3), 0.0f, 0.5f);
    labels.push_back(label(kCar, 42));
  }
  return cloud;
}

TEST_F(BevTest, InstanceIdCanBeWrittenOnItsCentroid) {
  std::vector<std::uint32_t> labels;
  const PointCloud cloud = carPoints(labels);
  BevOptions with_ids = bare();
  with_ids.instance_ids = true;
  with_ids.id_placement = IdPlacement::kCentroid;
  const Image im = renderBev(cloud, labels, config_, with_ids);
  // The same picture without ids, with "42" drawn centred on the centroid's pixel.
  Image expected = renderBev(cloud, labels, config_, bare());
  const auto c = *BevGrid(50.0, 0.1).pixelOf(19.05, 10.05);
  const int scale = with_ids.id_text_scale;
  drawText(expected, c.first - textWidth("42", scale) / 2, c.second - kGlyphAscent * scale / 2, "42",
           {{255, 255, 255}, scale, Rgb{0, 0, 0}});
  int differing = 0, white = 0;
  for (int y = 0; y < im.height(); ++y) {
    for (int x = 0; x < im.width(); ++x) {
      differing += im.at(x, y) != expected.at(x, y);
      white += im.at(x, y) == Rgb{255, 255, 255} && std::abs(x - c.first) < 20 && std::abs(y - c.second) < 20;
    }
  }
  EXPECT_EQ(differing, 0);
  EXPECT_GT(white, 20);  // the digits' strokes
}

TEST_F(BevTest, InstanceIdIsWrittenAboveItsPointsCentredOnItsCentroid) {
  std::vector<std::uint32_t> labels;
  const PointCloud cloud = carPoints(labels);
  BevOptions with_ids = bare();
  with_ids.instance_ids = true;
  const Image im = renderBev(cloud, labels, config_, with_ids);
  const Image without = renderBev(cloud, labels, config_, bare());
  const auto c = *BevGrid(50.0, 0.1).pixelOf(19.05, 10.05);
  const auto top = *BevGrid(50.0, 0.1).pixelOf(20.05, 10.05);  // the points' top row (x forward is up)
  const Rgb car = Rgb::fromHex(interop::instanceColorRgb(42));
  int white = 0, min_x = im.width(), max_x = -1, max_y = -1;
  for (int y = 0; y < im.height(); ++y) {
    for (int x = 0; x < im.width(); ++x) {
      if (without.at(x, y) == car) {
        EXPECT_EQ(im.at(x, y), car) << "the id hides the car at " << x << "," << y;
      }
      if (im.at(x, y) != Rgb{255, 255, 255} || without.at(x, y) == Rgb{255, 255, 255}) continue;
      ++white, min_x = std::min(min_x, x), max_x = std::max(max_x, x), max_y = std::max(max_y, y);
    }
  }
  EXPECT_GT(white, 20);
  EXPECT_LT(max_y, top.second - 1);                       // above the points (3 px squares)
  EXPECT_GT(max_y, top.second - 10);                      // and just above them
  EXPECT_LE(std::abs((min_x + max_x) / 2 - c.first), 1);  // centred on the centroid's column
}

TEST_F(BevTest, InstanceIdAtTheTopEdgeGoesBelow) {
  PointCloud cloud;
  cloud.push_back(49.95f, 0.05f, 0.0f, 0.5f);  // the top row
  BevOptions with_ids = bare();
  with_ids.instance_ids = true;
  const Image im = renderBev(cloud, {label(kCar, 3)}, config_, with_ids);
  int white = 0;
  for (int y = 0; y < 40; ++y)
    for (int x = 480; x < 520; ++x) white += im.at(x, y) == Rgb{255, 255, 255};
  EXPECT_GT(white, 10);
}

TEST_F(BevTest, StuffGetsNoId) {
  PointCloud cloud;
  cloud.push_back(20.05f, 0.05f, 0.0f, 0.5f);
  BevOptions with_ids = bare();
  with_ids.instance_ids = true;
  // Road with an instance id: stuff has no instances to name.
  const Image a = renderBev(cloud, {label(kRoad, 3)}, config_, with_ids);
  const Image b = renderBev(cloud, {label(kRoad, 3)}, config_, bare());
  for (int y = 0; y < a.height(); y += 1)
    for (int x = 0; x < a.width(); x += 1) ASSERT_EQ(a.at(x, y), b.at(x, y));
}

TEST_F(BevTest, PointsOutsideTheViewAndNonFinitePointsAreSkipped) {
  PointCloud cloud;
  cloud.push_back(80.0f, 0.0f, 0.0f, 0.5f);
  cloud.push_back(std::nanf(""), 0.0f, 0.0f, 0.5f);
  cloud.push_back(1.0f, 1.0f, std::nanf(""), 0.5f);
  EXPECT_NO_THROW(renderBev(cloud, {label(kRoad), label(kRoad), label(kRoad)}, config_, bare()));
}

TEST_F(BevTest, BadInputThrows) {
  PointCloud cloud;
  cloud.push_back(1.0f, 1.0f, 0.0f, 0.5f);
  try {
    renderBev(cloud, {}, config_, bare());
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kMismatch);
    EXPECT_NE(std::string(e.what()).find("0 labels for 1 points"), std::string::npos) << e.what();
  }
  BevOptions o = bare();
  o.point_size_px = 0;
  EXPECT_THROW(renderBev(cloud, {label(kRoad)}, config_, o), Error);
}

TEST_F(BevTest, RingsAreDrawnUnderThePoints) {
  BevOptions o = bare();
  o.ring_step_m = 10.0;
  const Image im = renderBev(PointCloud(), {}, config_, o);
  EXPECT_EQ(im.at(500 + 100, 500), o.ring);  // 10 m to the right of the sensor
  EXPECT_EQ(im.at(500, 500 - 200), o.ring);  // 20 m ahead
}

}  // namespace
}  // namespace pls4d::render
