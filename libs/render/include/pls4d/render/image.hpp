#pragma once
// An 8-bit RGB raster, row-major from the top-left corner, and the few drawing primitives the
// pictures need. Drawing clips silently at the borders; reading outside is an Error.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace pls4d::render {

struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
  // From 0x00RRGGBB (the form pls4d::interop colours come in).
  static constexpr Rgb fromHex(std::uint32_t rgb) {
    return {static_cast<std::uint8_t>(rgb >> 16), static_cast<std::uint8_t>(rgb >> 8), static_cast<std::uint8_t>(rgb)};
  }
  constexpr std::uint32_t hex() const { return (std::uint32_t{r} << 16) | (std::uint32_t{g} << 8) | b; }
  constexpr bool operator==(const Rgb& o) const { return r == o.r && g == o.g && b == o.b; }
  constexpr bool operator!=(const Rgb& o) const { return !(*this == o); }
};

struct Rect {
  int x = 0, y = 0, width = 0, height = 0;
  bool empty() const { return width <= 0 || height <= 0; }
  bool contains(int px, int py) const { return px >= x && py >= y && px < x + width && py < y + height; }
};

class Image {
 public:
  Image() = default;
  // Throws pls4d::Error (kInvalidArgument) for negative or huge (> 32768) sizes.
  Image(int width, int height, Rgb fill = {});

  int width() const { return width_; }
  int height() const { return height_; }
  bool inside(int x, int y) const { return x >= 0 && y >= 0 && x < width_ && y < height_; }
  // Throws pls4d::Error (kInvalidArgument) outside the image.
  Rgb at(int x, int y) const;
  // No-op outside the image.
  void set(int x, int y, Rgb c) {
    if (!inside(x, y)) return;
    auto* p = &rgb_[offset(x, y)];
    p[0] = c.r, p[1] = c.g, p[2] = c.b;
  }
  // Row-major r, g, b bytes, 3 * width per row.
  const std::uint8_t* data() const { return rgb_.data(); }

  void fill(Rgb c) { fillRect({0, 0, width_, height_}, c); }
  void fillRect(const Rect& r, Rgb c);
  void strokeRect(const Rect& r, Rgb c);           // one-pixel outline
  void circle(int cx, int cy, int radius, Rgb c);  // one-pixel outline
  // Copies `src` with its top-left corner at (x, y).
  void blit(const Image& src, int x, int y);

 private:
  // Byte offset of pixel (x, y), which must be inside.
  std::size_t offset(int x, int y) const {
    return (static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(x)) * 3;
  }

  int width_ = 0, height_ = 0;
  std::vector<std::uint8_t> rgb_;
};

// `images` left to right, top-aligned, on `background` (height: the tallest).
Image besideEachOther(const std::vector<Image>& images, Rgb background = {});
// `images` top to bottom, left-aligned (width: the widest).
Image aboveEachOther(const std::vector<Image>& images, Rgb background = {});

}  // namespace pls4d::render
