#include "pls4d/render/image.hpp"

#include <gtest/gtest.h>

#include "pls4d/core/error.hpp"

namespace pls4d::render {
namespace {

constexpr Rgb kRed{255, 0, 0}, kBlue{0, 0, 255};

TEST(ImageTest, FillsAndReadsPixels) {
  Image im(4, 3, kBlue);
  EXPECT_EQ(im.width(), 4);
  EXPECT_EQ(im.height(), 3);
  EXPECT_EQ(im.at(3, 2), kBlue);
  im.set(1, 2, kRed);
  EXPECT_EQ(im.at(1, 2), kRed);
  EXPECT_EQ(im.data()[(2 * 4 + 1) * 3], 255);  // row-major r, g, b
}

TEST(ImageTest, DrawingClipsAndReadingOutsideThrows) {
  Image im(4, 4);
  im.set(-1, 0, kRed);
  im.set(4, 0, kRed);
  im.fillRect({2, 2, 10, 10}, kRed);  // clipped to the 2x2 corner
  int red = 0;
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 4; ++x) red += im.at(x, y) == kRed;
  EXPECT_EQ(red, 4);
  EXPECT_THROW(im.at(4, 0), Error);
  EXPECT_THROW(Image(-1, 2), Error);
}

TEST(ImageTest, BlitClipsAtEveryBorder) {
  Image src(3, 3);
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 3; ++x) src.set(x, y, {static_cast<std::uint8_t>(x), static_cast<std::uint8_t>(y), 9});
  Image dst(4, 4, kBlue);
  dst.blit(src, -1, -1);  // src (1..2, 1..2) lands on dst (0..1, 0..1)
  EXPECT_EQ(dst.at(0, 0), (Rgb{1, 1, 9}));
  EXPECT_EQ(dst.at(1, 1), (Rgb{2, 2, 9}));
  EXPECT_EQ(dst.at(2, 2), kBlue);
  dst.blit(src, 3, 2);  // only src column 0, rows 0..1
  EXPECT_EQ(dst.at(3, 2), (Rgb{0, 0, 9}));
  EXPECT_EQ(dst.at(3, 3), (Rgb{0, 1, 9}));
  EXPECT_EQ(dst.at(2, 3), kBlue);
  dst.blit(src, 10, 10);  // entirely outside
  dst.blit(src, -10, 0);
  EXPECT_EQ(dst.at(2, 2), kBlue);
}

TEST(ImageTest, HexRoundTrip) {
  EXPECT_EQ(Rgb::fromHex(0x123456), (Rgb{0x12, 0x34, 0x56}));
  EXPECT_EQ((Rgb{0x12, 0x34, 0x56}).hex(), 0x123456u);
}

TEST(ImageTest, CircleAndOutlineStayOnTheirPixels) {
  Image im(21, 21);
  im.circle(10, 10, 5, kRed);
  EXPECT_EQ(im.at(15, 10), kRed);
  EXPECT_EQ(im.at(10, 5), kRed);
  EXPECT_EQ(im.at(10, 10), Rgb{});
  im.strokeRect({0, 0, 3, 3}, kBlue);
  EXPECT_EQ(im.at(2, 2), kBlue);
  EXPECT_EQ(im.at(1, 1), Rgb{});
}

TEST(ImageTest, SideBySideAndStacked) {
  const Image a(3, 2, kRed), b(5, 4, kBlue);
  const Image row = besideEachOther({a, b});
  EXPECT_EQ(row.width(), 8);
  EXPECT_EQ(row.height(), 4);
  EXPECT_EQ(row.at(0, 0), kRed);
  EXPECT_EQ(row.at(0, 3), Rgb{});  // below the shorter one: background
  EXPECT_EQ(row.at(3, 0), kBlue);
  const Image column = aboveEachOther({a, b});
  EXPECT_EQ(column.width(), 5);
  EXPECT_EQ(column.height(), 6);
  EXPECT_EQ(column.at(0, 2), kBlue);
}

}  // namespace
}  // namespace pls4d::render
