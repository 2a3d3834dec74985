#include "pls4d/render/image.hpp"

#include <algorithm>
#include <string>

#include "pls4d/core/error.hpp"

namespace pls4d::render {

namespace {
constexpr int kMaxSide = 32768;  // far above any picture here; keeps width * height * 3 in range
}

Image::Image(int width, int height, Rgb fill) : width_(width), height_(height) {
  if (width < 0 || height < 0 || width > kMaxSide || height > kMaxSide) {
    throw Error(
        ErrorCode::kInvalidArgument, "render::Image",
        "size " + std::to_string(width) + "x" + std::to_string(height) + " outside 0.." + std::to_string(kMaxSide));
  }
  rgb_.resize(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 3);
  this->fill(fill);
}

Rgb Image::at(int x, int y) const {
  if (!inside(x, y)) {
    throw Error(ErrorCode::kInvalidArgument, "render::Image",
                "pixel (" + std::to_string(x) + ", " + std::to_string(y) + ") outside " + std::to_string(width_) + "x" +
                    std::to_string(height_));
  }
  const auto* p = &rgb_[offset(x, y)];
  return {p[0], p[1], p[2]};
}

void Image::fillRect(const Rect& r, Rgb c) {
  const int x0 = std::max(r.x, 0), x1 = std::min(r.x + r.width, width_);
  const int y0 = std::max(r.y, 0), y1 = std::min(r.y + r.height, height_);
  if (x0 >= x1 || y0 >= y1) return;  // wholly outside: offset(x0, y) would point past the image
  for (int y = y0; y < y1; ++y) {
    auto* p = &rgb_[offset(x0, y)];
    for (int x = x0; x < x1; ++x, p += 3) p[0] = c.r, p[1] = c.g, p[2] = c.b;
  }
}

void Image::strokeRect(const Rect& r, Rgb c) {
  if (r.empty()) return;
  fillRect({r.x, r.y, r.width, 1}, c);
  fillRect({r.x, r.y + r.height - 1, r.width, 1}, c);
  fillRect({r.x, r.y, 1, r.height}, c);
  fillRect({r.x + r.width - 1, r.y, 1, r.height}, c);
}

void Image::circle(int cx, int cy, int radius, Rgb c) {
  // Midpoint circle: eight symmetric points per step, no gaps at any radius.
  int x = radius, y = 0, err = 1 - radius;
  while (x >= y) {
    const int octants[8][2] = {{x, y}, {y, x}, {-y, x}, {-x, y}, {-x, -y}, {-y, -x}, {y, -x}, {x, -y}};
    for (const auto& d : octants) set(cx + d[0], cy + d[1], c);
    ++y;
    if (err < 0) {
      err += 2 * y + 1;
    } else {
      --x;
      err += 2 * (y - x) + 1;
    }
  }
}

void Image::blit(const Image& src, int x, int y) {
  // Row by row: the pictures are composed of a few large blocks.
  const int sx0 = std::max(0, -x), sx1 = std::min(src.width_, width_ - x);
  if (sx1 <= sx0) return;
  const auto row_bytes = static_cast<std::size_t>(sx1 - sx0) * 3;
  for (int sy = std::max(0, -y); sy < src.height_ && y + sy < height_; ++sy) {
    const auto* from = &src.rgb_[src.offset(sx0, sy)];
    auto* to = &rgb_[offset(x + sx0, y + sy)];
    std::copy(from, from + row_bytes, to);
  }
}

Image besideEachOther(const std::vector<Image>& images, Rgb background) {
  int width = 0, height = 0;
  for (const auto& im : images) width += im.width(), height = std::max(height, im.height());
  Image out(width, height, background);
  int x = 0;
  for (const auto& im : images) out.blit(im, x, 0), x += im.width();
  return out;
}

Image aboveEachOther(const std::vector<Image>& images, Rgb background) {
  int width = 0, height = 0;
  for (const auto& im : images) height += im.height(), width = std::max(width, im.width());
  Image out(width, height, background);
  int y = 0;
  for (const auto& im : images) out.blit(im, 0, y), y += im.height();
  return out;
}

}  // namespace pls4d::render
