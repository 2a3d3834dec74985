#include "pls4d/render/font.hpp"

#include <gtest/gtest.h>

#include <string>

namespace pls4d::render {
namespace {

constexpr Rgb kInk{255, 255, 255};

int inkCount(const Image& im, Rgb c = kInk) {
  int n = 0;
  for (int y = 0; y < im.height(); ++y)
    for (int x = 0; x < im.width(); ++x) n += im.at(x, y) == c;
  return n;
}

TEST(FontTest, Width) {
  EXPECT_EQ(textWidth("", 1), 0);
  EXPECT_EQ(textWidth("1", 1), 5);
  EXPECT_EQ(textWidth("12", 1), 11);
  EXPECT_EQ(textWidth("12", 3), 33);
  EXPECT_EQ(textHeight(2), 18);  // 7 rows and 2 of descenders
}

TEST(FontTest, DrawsTheGlyphWhereAsked) {
  Image im(20, 20);
  drawText(im, 4, 6, "1", {kInk, 1, std::nullopt});
  // '1': the stem in the middle column, the base across three columns.
  EXPECT_EQ(im.at(4 + 2, 6), kInk);
  EXPECT_EQ(im.at(4 + 2, 6 + 3), kInk);
  EXPECT_EQ(im.at(4 + 1, 6 + 6), kInk);
  EXPECT_EQ(im.at(4 + 0, 6), Rgb{});
  EXPECT_EQ(inkCount(im), 10);
  // Nothing outside its 5x7 box.
  for (int y = 0; y < 20; ++y)
    for (int x = 0; x < 20; ++x) {
      if (!Rect{4, 6, 5, 7}.contains(x, y)) {
        EXPECT_EQ(im.at(x, y), Rgb{}) << x << "," << y;
      }
    }
}

TEST(FontTest, ScaleMultipliesEveryPixel) {
  Image one(20, 20), two(40, 40);
  drawText(one, 0, 0, "7", {kInk, 1, std::nullopt});
  drawText(two, 0, 0, "7", {kInk, 2, std::nullopt});
  EXPECT_EQ(inkCount(two), 4 * inkCount(one));
  for (int y = 0; y < 20; ++y)
    for (int x = 0; x < 20; ++x) EXPECT_EQ(two.at(2 * x + 1, 2 * y + 1), one.at(x, y));
}

TEST(FontTest, OutlineSurroundsTheStrokes) {
  Image im(20, 20);
  const Rgb black_outline{1, 2, 3};
  drawText(im, 5, 5, "1", {kInk, 1, black_outline});
  EXPECT_EQ(inkCount(im), 10);
  EXPECT_EQ(im.at(5 + 2, 5 - 1), black_outline);  // above the stem's top
  EXPECT_EQ(im.at(5 + 3, 5 + 3), black_outline);  // right of the stem
}

TEST(FontTest, DescendersGoBelowTheBaseline) {
  Image g(8, 10), a(8, 10);
  drawText(g, 0, 0, "g", {kInk, 1, std::nullopt});
  drawText(a, 0, 0, "a", {kInk, 1, std::nullopt});
  int g_below = 0, a_below = 0;
  for (int y = kGlyphAscent; y < kGlyphHeight; ++y) {
    for (int x = 0; x < 8; ++x) {
      g_below += g.at(x, y) == kInk;
      a_below += a.at(x, y) == kInk;
    }
  }
  EXPECT_GT(g_below, 0);
  EXPECT_EQ(a_below, 0);
}

TEST(FontTest, EveryPrintableCharacterHasInkButSpace) {
  for (char c = '!'; c <= '~'; ++c) {
    Image im(8, 10);
    drawText(im, 0, 0, std::string(1, c), {kInk, 1, std::nullopt});
    EXPECT_GT(inkCount(im), 0) << c;
  }
  Image space(8, 10);
  drawText(space, 0, 0, " ", {kInk, 1, std::nullopt});
  EXPECT_EQ(inkCount(space), 0);
}

TEST(FontTest, UnknownCharactersDrawAsQuestionMarks) {
  Image a(8, 10), b(8, 10);
  drawText(a, 0, 0, "\x01", {kInk, 1, std::nullopt});
  drawText(b, 0, 0, "?", {kInk, 1, std::nullopt});
  for (int y = 0; y < 10; ++y)
    for (int x = 0; x < 8; ++x) EXPECT_EQ(a.at(x, y), b.at(x, y)) << x << "," << y;
  EXPECT_GT(inkCount(a), 0);
}

TEST(FontTest, UpwardTextIsTheHorizontalTextTurned) {
  Image flat(20, 10), up(10, 20);  // "Ab": 11 x 9
  drawText(flat, 0, 0, "Ab", {kInk, 1, std::nullopt});
  drawTextUp(up, 0, 20, "Ab", {kInk, 1, std::nullopt});
  // Counter-clockwise: flat (u, v) lands at up (v, 19 - u).
  for (int v = 0; v < 10; ++v)
    for (int u = 0; u < 20; ++u) EXPECT_EQ(flat.at(u, v), up.at(v, 19 - u)) << u << "," << v;
}

}  // namespace
}  // namespace pls4d::render
