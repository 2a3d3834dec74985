#include "png_check.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <nlohmann/json.hpp>

namespace pls4d::render::testing {
namespace {

namespace fs = std::filesystem;

std::string quote(const std::string& s) { return "'" + s + "'"; }

}  // namespace

std::optional<std::string> pngjsMissing() {
  const std::string node = PLS4D_NODE_PATH;
  if (node.empty() || node.find("NOTFOUND") != std::string::npos || !fs::exists(node)) return "node not found";
  const fs::path module = fs::path(PLS4D_CHECK_PNG_SCRIPT).parent_path() / "node_modules" / "pngjs";
  if (!fs::is_directory(module)) return module.string() + " missing (npm ci in tests/node)";
  return std::nullopt;
}

std::optional<DecodedPng> decodeWithPngjs(const fs::path& file, const std::vector<std::pair<int, int>>& pixels) {
  std::string cmd = quote(PLS4D_NODE_PATH) + " " + quote(PLS4D_CHECK_PNG_SCRIPT) + " " + quote(file.string());
  for (const auto& [x, y] : pixels) cmd += " " + std::to_string(x) + "," + std::to_string(y);
  cmd += " 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  if (pipe == nullptr) {
    ADD_FAILURE() << "cannot run " << cmd;
    return std::nullopt;
  }
  std::string out;
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, pipe)) > 0;) out.append(buf, n);
  const int status = pclose(pipe);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    ADD_FAILURE() << "pngjs could not decode " << file << ": " << out;
    return std::nullopt;
  }
  const auto j = nlohmann::json::parse(out);
  DecodedPng d;
  d.width = j.at("width");
  d.height = j.at("height");
  d.color_type = j.at("colorType");
  d.bit_depth = j.at("bitDepth");
  d.alpha_min = j.at("alphaMin");
  d.fnv1a = j.at("fnv1a");
  for (const auto& p : j.at("pixels")) d.pixels.push_back({p.at(0), p.at(1), p.at(2)});
  return d;
}

std::uint32_t fnv1a(const Image& image) {
  std::uint32_t h = 0x811c9dc5u;
  const std::size_t n = static_cast<std::size_t>(image.width()) * static_cast<std::size_t>(image.height()) * 3;
  for (std::size_t i = 0; i < n; ++i) {
    h ^= image.data()[i];
    h *= 0x01000193u;
  }
  return h;
}

}  // namespace pls4d::render::testing
