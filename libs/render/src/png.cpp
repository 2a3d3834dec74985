#include "pls4d/render/png.hpp"

#include <png.h>

#include <cstring>

#include "pls4d/core/atomic_file.hpp"
#include "pls4d/core/error.hpp"

namespace pls4d::render {

std::string encodePng(const Image& image) {
  if (image.width() == 0 || image.height() == 0) {
    throw Error(ErrorCode::kInvalidArgument, "render::encodePng", "empty image (PNG needs at least 1x1 pixels)");
  }
  // libpng's simplified API: errors come back as a message, not as a longjmp through C++ frames.
  png_image png;
  std::memset(&png, 0, sizeof png);
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(image.width());
  png.height = static_cast<png_uint_32>(image.height());
  png.format = PNG_FORMAT_RGB;
  png.flags = PNG_IMAGE_FLAG_FAST;
  const png_int_32 stride = 3 * image.width();
  // One pass into a buffer of the worst-case size (asking for the size first would compress twice).
  // FLAG_FAST: zlib's quick settings; pictures of scans are mostly flat background and stay small.
  png_alloc_size_t size = PNG_IMAGE_PNG_SIZE_MAX(png);
  std::string bytes(size, '\0');
  if (png_image_write_to_memory(&png, bytes.data(), &size, 0, image.data(), stride, nullptr) == 0) {
    const std::string message = png.message;
    png_image_free(&png);
    throw Error(ErrorCode::kFormat, "render::encodePng", "libpng: " + message);
  }
  bytes.resize(size);
  return bytes;
}

void writePng(const std::filesystem::path& file, const Image& image) {
  std::string bytes;
  try {
    bytes = encodePng(image);
  } catch (const Error& e) {
    throw Error(e.code(), file.string(), e.message());
  }
  writeFileAtomically(file, bytes);
}

}  // namespace pls4d::render
