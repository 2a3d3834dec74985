#pragma once
// PNG encoding of an Image (8-bit RGB, no alpha) with libpng.
#include <filesystem>
#include <string>

#include "pls4d/render/image.hpp"

namespace pls4d::render {

// The bytes of a PNG file. Throws pls4d::Error (kInvalidArgument) for an empty image and
// (kFormat) when libpng fails, with libpng's message.
std::string encodePng(const Image& image);
// encodePng written atomically (pls4d/core/atomic_file.hpp), creating the folder; Errors name
// the file.
void writePng(const std::filesystem::path& file, const Image& image);

}  // namespace pls4d::render
