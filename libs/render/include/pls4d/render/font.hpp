#pragma once
// Short text (ids, class names, titles, axis labels) in a fixed 5x7 pixel font with two rows of
// descenders (a 5x9 cell), covering printable ASCII; other characters draw as '?'.
#include <optional>
#include <string_view>

#include "pls4d/render/image.hpp"

namespace pls4d::render {

constexpr int kGlyphWidth = 5;
constexpr int kGlyphAscent = 7;   // rows above the baseline (capitals, digits)
constexpr int kGlyphHeight = 9;   // the ascent plus 2 rows of descenders
constexpr int kGlyphAdvance = 6;  // glyph plus one column of space

struct TextStyle {
  Rgb color{255, 255, 255};
  int scale = 1;               // each font pixel becomes scale x scale pixels
  std::optional<Rgb> outline;  // a ring around every stroke, for text over busy pictures
};

// Size of `text` laid out horizontally, in pixels (without the outline).
int textWidth(std::string_view text, int scale);
inline int textHeight(int scale) { return kGlyphHeight * scale; }

// Horizontal text with its top-left corner at (x, y).
void drawText(Image& image, int x, int y, std::string_view text, const TextStyle& style);
// Text turned 90 degrees counter-clockwise, reading bottom to top, its bottom-left corner at
// (x, y_bottom): textHeight wide, textWidth tall.
void drawTextUp(Image& image, int x, int y_bottom, std::string_view text, const TextStyle& style);

}  // namespace pls4d::render
