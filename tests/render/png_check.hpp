#pragma once
// Decoding PNG files with pngjs (tests/node/check_png.js), a decoder independent of libpng.
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "pls4d/render/image.hpp"

namespace pls4d::render::testing {

struct DecodedPng {
  int width = 0, height = 0;
  int color_type = -1, bit_depth = -1, alpha_min = -1;
  std::uint32_t fnv1a = 0;  // over the RGB bytes, row-major
  std::vector<Rgb> pixels;  // at the requested positions
};

// Why pngjs cannot run here (node or tests/node/node_modules/pngjs missing), or nullopt.
std::optional<std::string> pngjsMissing();
// Decodes `file`; fails the current test (ADD_FAILURE) and returns nullopt when node fails.
std::optional<DecodedPng> decodeWithPngjs(const std::filesystem::path& file,
                                          const std::vector<std::pair<int, int>>& pixels = {});
// The same FNV-1a as check_png.js, over an Image's bytes.
std::uint32_t fnv1a(const Image& image);

}  // namespace pls4d::render::testing

// Skips the test when pngjs cannot run, or fails it when CI=true (CI must decode every PNG).
#define PLS4D_REQUIRE_PNGJS()                                                                      \
  if (const auto missing_ = ::pls4d::render::testing::pngjsMissing()) {                            \
    const char* ci_ = std::getenv("CI");                                                           \
    if (ci_ != nullptr && std::string(ci_) == "true") GTEST_FAIL() << "CI=true but " << *missing_; \
    GTEST_SKIP() << *missing_ << ": PNG decoding test skipped (scripts/setup installs it)";        \
  }
