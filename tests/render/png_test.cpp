// PNG files written by libs/render, decoded by pngjs (tests/node/check_png.js), not by libpng.
#include "pls4d/render/png.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "pls4d/core/error.hpp"
#include "pls4d/core/label_config.hpp"
#include "pls4d/interop/label_colors.hpp"
#include "pls4d/render/bev.hpp"
#include "pls4d/testing/test_paths.hpp"
#include "png_check.hpp"

namespace pls4d::render {
namespace {

namespace fs = std::filesystem;

// Every pixel different: a decoder that swaps channels, rows or columns gives another hash.
Image gradient(int w, int h) {
  Image im(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      im.set(x, y,
             {static_cast<std::uint8_t>(x * 37), static_cast<std::uint8_t>(y * 53),
              static_cast<std::uint8_t>((x * 7 + y * 11) ^ 0x5a)});
  return im;
}

TEST(PngTest, StartsWithThePngSignature) {
  const std::string bytes = encodePng(gradient(3, 2));
  ASSERT_GT(bytes.size(), 8u);
  EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
}

TEST(PngTest, PngjsDecodesExactlyTheImage) {
  PLS4D_REQUIRE_PNGJS();
  pls4d::testing::TempDir tmp("pls4d-png");
  const Image im = gradient(7, 5);
  const fs::path file = tmp.path() / "sub" / "gradient.png";  // the folder is created
  writePng(file, im);
  const auto d = testing::decodeWithPngjs(file, {{0, 0}, {6, 0}, {3, 4}});
  ASSERT_TRUE(d);
  EXPECT_EQ(d->width, 7);
  EXPECT_EQ(d->height, 5);
  EXPECT_EQ(d->color_type, 2);  // truecolour, no alpha
  EXPECT_EQ(d->bit_depth, 8);
  EXPECT_EQ(d->alpha_min, 255);
  EXPECT_EQ(d->fnv1a, testing::fnv1a(im));
  ASSERT_EQ(d->pixels.size(), 3u);
  EXPECT_EQ(d->pixels[0], im.at(0, 0));
  EXPECT_EQ(d->pixels[1], im.at(6, 0));
  EXPECT_EQ(d->pixels[2], im.at(3, 4));
}

TEST(PngTest, ABirdsEyeViewDecodesWithThePointOnItsPixel) {
  PLS4D_REQUIRE_PNGJS();
  pls4d::testing::TempDir tmp("pls4d-png");
  const LabelConfig config = LabelConfig::loadDefault();
  PointCloud cloud;
  cloud.push_back(10.05f, -5.05f, 0.0f, 0.5f);  // road, 10 m ahead, 5 m to the right
  BevOptions o;
  o.point_size_px = 1;
  o.ring_step_m = 0.0;
  const Image im = renderBev(cloud, {40}, config, o);
  writePng(tmp.path() / "bev.png", im);
  const auto d = testing::decodeWithPngjs(tmp.path() / "bev.png", {{550, 399}, {551, 399}});
  ASSERT_TRUE(d);
  EXPECT_EQ(d->width, 1000);
  EXPECT_EQ(d->height, 1000);
  EXPECT_EQ(d->fnv1a, testing::fnv1a(im));
  EXPECT_EQ(d->pixels[0], Rgb::fromHex(interop::labelColorRgb(40, config)));
  EXPECT_EQ(d->pixels[1], o.background);
}

TEST(PngTest, ErrorsNameTheFile) {
  pls4d::testing::TempDir tmp("pls4d-png");
  const fs::path blocker = tmp.path() / "a-file";
  std::ofstream(blocker) << "x";
  const fs::path file = blocker / "picture.png";  // its folder would be a file
  try {
    writePng(file, gradient(2, 2));
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kIo);
    EXPECT_NE(std::string(e.what()).find(blocker.string()), std::string::npos) << e.what();
  }
  try {
    writePng(tmp.path() / "empty.png", Image(0, 3));
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kInvalidArgument);
    EXPECT_NE(std::string(e.what()).find("empty.png"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(tmp.path() / "empty.png"));
}

}  // namespace
}  // namespace pls4d::render
