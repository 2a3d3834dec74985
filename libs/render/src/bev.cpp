#include "pls4d/render/bev.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <string>
#include <unordered_map>

#include "pls4d/core/error.hpp"
#include "pls4d/interop/label_colors.hpp"
#include "pls4d/render/font.hpp"

namespace pls4d::render {
namespace {

constexpr int kMaxBevSize = 8192;

struct InstanceExtent {
  double x = 0.0, y = 0.0;  // sums, for the centroid
  std::size_t n = 0;
  int min_row = std::numeric_limits<int>::max(), max_row = -1;  // pixel rows its points cover
};

}  // namespace

BevGrid::BevGrid(double extent_m, double resolution_m) : extent_m_(extent_m), resolution_m_(resolution_m), size_(0) {
  if (!(std::isfinite(extent_m) && extent_m > 0.0) || !(std::isfinite(resolution_m) && resolution_m > 0.0)) {
    throw Error(ErrorCode::kInvalidArgument, "bird's-eye view",
                "extent and resolution must be positive (extent " + std::to_string(extent_m) + " m, resolution " +
                    std::to_string(resolution_m) + " m)");
  }
  const double size = std::ceil(2.0 * extent_m / resolution_m - 1e-9);
  if (size > kMaxBevSize) {
    throw Error(ErrorCode::kInvalidArgument, "bird's-eye view",
                "extent / resolution gives " + std::to_string(static_cast<long long>(size)) + " pixels, above " +
                    std::to_string(kMaxBevSize));
  }
  size_ = static_cast<int>(size);
}

std::optional<std::pair<int, int>> BevGrid::pixelOf(double x, double y) const {
  const double col = std::floor((extent_m_ - y) / resolution_m_);
  const double row = std::floor((extent_m_ - x) / resolution_m_);
  if (!(col >= 0.0 && row >= 0.0 && col < size_ && row < size_)) return std::nullopt;  // NaN fails too
  return std::pair{static_cast<int>(col), static_cast<int>(row)};
}

Image renderBev(const PointCloud& cloud, const std::vector<std::uint32_t>& labels, const LabelConfig& config,
                const BevOptions& options) {
  if (labels.size() != cloud.size()) {
    throw Error(ErrorCode::kMismatch, "bird's-eye view",
                std::to_string(labels.size()) + " labels for " + std::to_string(cloud.size()) + " points");
  }
  for (int size : {options.point_size_px, options.thing_point_size_px}) {
    if (size < 1 || size > 32) {
      throw Error(ErrorCode::kInvalidArgument, "bird's-eye view",
                  "point size " + std::to_string(size) + " px outside 1..32");
    }
  }
  const BevGrid grid(options.extent_m, options.resolution_m);
  const int n = grid.size();
  Image image(n, n, options.background);

  if (options.ring_step_m > 0.0) {
    const TextStyle ring_text{options.ring_text, 2, std::nullopt};
    for (double r = options.ring_step_m; r <= options.extent_m + 1e-9; r += options.ring_step_m) {
      const int radius = static_cast<int>(std::lround(r / options.resolution_m));
      image.circle(n / 2, n / 2, radius, options.ring);
      const std::string label = std::to_string(static_cast<long long>(std::lround(r))) + " m";
      // Up and to the right on the ring, off the road ahead, under the points.
      const int d = static_cast<int>(std::lround(radius * 0.7071));
      if (radius > 3 * textHeight(ring_text.scale)) drawText(image, n / 2 + d + 4, n / 2 - d - 4, label, ring_text);
    }
  }

  // What ends on top of a pixel: things over stuff (a car is never hidden under the road around
  // it), otherwise the highest point, as seen from above.
  std::vector<float> top(static_cast<std::size_t>(n) * static_cast<std::size_t>(n),
                         -std::numeric_limits<float>::infinity());
  std::unordered_map<std::uint32_t, Rgb> colors;      // per label value: few distinct values per scan
  std::map<std::uint32_t, InstanceExtent> instances;  // per instance id, in id order for drawing
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const auto p = cloud.xyz(i);
    if (!std::isfinite(p.z())) continue;
    const auto px = grid.pixelOf(p.x(), p.y());
    if (!px) continue;
    const std::uint32_t label = labels[i];
    const bool thing = (label >> 16) != 0 && config.isThing(config.toLearning(label & 0xFFFFu));
    auto it = colors.find(label);
    if (it == colors.end()) it = colors.emplace(label, Rgb::fromHex(interop::labelColorRgb(label, config))).first;
    const float key = p.z() + (thing ? 1.0e4f : 0.0f);
    const int size = thing ? options.thing_point_size_px : options.point_size_px, half = (size - 1) / 2;
    for (int dy = -half; dy < size - half; ++dy) {
      for (int dx = -half; dx < size - half; ++dx) {
        const int col = px->first + dx, row = px->second + dy;
        if (!image.inside(col, row)) continue;
        float& t = top[static_cast<std::size_t>(row) * static_cast<std::size_t>(n) + static_cast<std::size_t>(col)];
        if (key < t) continue;
        t = key;
        image.set(col, row, it->second);
      }
    }
    if (thing) {
      InstanceExtent& e = instances[label >> 16];
      e.x += p.x(), e.y += p.y(), ++e.n;
      e.min_row = std::min(e.min_row, px->second - half);
      e.max_row = std::max(e.max_row, px->second + size - 1 - half);
    }
  }

  // Ego vehicle: a car-sized outline (4.5 m x 1.8 m, sensor near its middle), white.
  const int car_l = std::max(3, static_cast<int>(std::lround(4.5 / options.resolution_m)));
  const int car_w = std::max(2, static_cast<int>(std::lround(1.8 / options.resolution_m)));
  image.strokeRect({n / 2 - car_w / 2, n / 2 - car_l / 2, car_w, car_l}, {255, 255, 255});

  if (options.instance_ids) {
    const TextStyle style{{255, 255, 255}, options.id_text_scale, Rgb{0, 0, 0}};
    const int digits_h = kGlyphAscent * style.scale, gap = std::max(1, style.scale / 2) + 2;  // outline + space
    for (const auto& [id, e] : instances) {
      const auto px = grid.pixelOf(e.x / static_cast<double>(e.n), e.y / static_cast<double>(e.n));
      if (!px) continue;
      const std::string text = std::to_string(id);
      const int w = textWidth(text, style.scale);
      int x = px->first - w / 2, y = px->second - digits_h / 2;
      if (options.id_placement == IdPlacement::kAbove) {
        x = std::clamp(x, gap, std::max(gap, n - w - gap));
        y = e.min_row - gap - digits_h;
        if (y < gap) y = e.max_row + 1 + gap;
      }
      drawText(image, x, y, text, style);
    }
  }
  return image;
}

}  // namespace pls4d::render
