#include "pls4d/render/frame_picture.hpp"

#include <algorithm>
#include <string>
#include <vector>

#include "pls4d/core/error.hpp"
#include "pls4d/interop/label_colors.hpp"
#include "pls4d/render/font.hpp"

namespace pls4d::render {
namespace {

constexpr Rgb kText{235, 235, 235};
constexpr Rgb kStrip{40, 40, 46};  // title, caption and legend strips, a shade above the views
constexpr Rgb kDivider{110, 110, 120};

Image strip(int width, const std::string& text, int scale, bool centred) {
  const int pad = 2 * scale + 2;
  Image im(width, textHeight(scale) + 2 * pad, kStrip);
  const int x = centred ? (width - textWidth(text, scale)) / 2 : pad;
  drawText(im, x, pad, text, {kText, scale, std::nullopt});
  return im;
}

Image titledView(const PointCloud& cloud, const std::vector<std::uint32_t>& labels, const LabelConfig& config,
                 const FramePictureOptions& options, const std::string& title) {
  const Image view = renderBev(cloud, labels, config, options.bev);
  return aboveEachOther({strip(view.width(), title, options.text_scale, true), view}, kStrip);
}

// Raw classes present, most points first; a thing class whose points carry instance ids gets a
// swatch of instance colours, since its points are not drawn in the class colour.
Image legend(int width, const std::vector<const std::vector<std::uint32_t>*>& label_sets, const LabelConfig& config,
             int scale) {
  struct Entry {
    std::size_t points = 0;
    bool instances = false;
  };
  std::vector<Entry> present(1u << 16);  // per raw id (16 bits): no lookup per point
  for (const auto* labels : label_sets) {
    for (std::uint32_t l : *labels) {
      Entry& e = present[l & 0xFFFFu];
      ++e.points;
      e.instances |= (l >> 16) != 0;
    }
  }
  std::vector<std::pair<std::uint32_t, Entry>> entries;
  for (std::uint32_t raw = 0; raw < present.size(); ++raw) {
    if (present[raw].points == 0) continue;
    present[raw].instances &= config.isThing(config.toLearning(raw));
    entries.emplace_back(raw, present[raw]);
  }
  std::stable_sort(entries.begin(), entries.end(),
                   [](const auto& a, const auto& b) { return a.second.points > b.second.points; });

  const int pad = 2 * scale + 2, swatch = textHeight(scale), gap = 4 * scale + 4, line = textHeight(scale) + pad;
  // Lays the entries out in rows (a dry run first, to know the height).
  auto layout = [&](Image* im) {
    int x = pad, y = pad;
    for (const auto& [raw, e] : entries) {
      const std::string name = config.isKnownRaw(raw) ? config.rawName(raw) : "unknown " + std::to_string(raw);
      const int w = swatch + scale + 2 + textWidth(name, scale);
      if (x > pad && x + w > width - pad) x = pad, y += line;
      if (im) {
        if (e.instances) {
          for (int k = 0; k < 3; ++k) {
            const Rgb c = Rgb::fromHex(interop::instanceColorRgb(static_cast<std::uint32_t>(k + 1)));
            im->fillRect({x + k * swatch / 3, y, k == 2 ? swatch - 2 * (swatch / 3) : swatch / 3, swatch}, c);
          }
        } else {
          im->fillRect({x, y, swatch, swatch}, Rgb::fromHex(interop::labelColorRgb(raw, config)));
        }
        im->strokeRect({x, y, swatch, swatch}, kDivider);
        drawText(*im, x + swatch + scale + 2, y, name, {kText, scale, std::nullopt});
      }
      x += w + gap;
    }
    return y + line;
  };
  Image im(width, entries.empty() ? 1 : layout(nullptr), kStrip);
  layout(&im);
  return im;
}

}  // namespace

Image renderFramePicture(const PointCloud& cloud, const std::vector<std::uint32_t>& prediction,
                         const std::vector<std::uint32_t>* ground_truth, const LabelConfig& config,
                         const FramePictureOptions& options) {
  if (ground_truth && ground_truth->size() != cloud.size()) {
    throw Error(
        ErrorCode::kMismatch, "frame picture",
        std::to_string(ground_truth->size()) + " ground-truth labels for " + std::to_string(cloud.size()) + " points");
  }
  std::vector<Image> views{titledView(cloud, prediction, config, options, "prediction")};
  if (ground_truth) {
    views.push_back(titledView(cloud, *ground_truth, config, options, "ground truth"));
    // A divider down the left edge of the second view (inside it, so the width stays 2x).
    Image& right = views.back();
    right.fillRect({0, 0, 2, right.height()}, kDivider);
  }
  std::vector<Image> rows;
  const Image views_row = besideEachOther(views, kStrip);
  if (!options.caption.empty()) rows.push_back(strip(views_row.width(), options.caption, options.text_scale, false));
  rows.push_back(views_row);
  if (options.legend) {
    std::vector<const std::vector<std::uint32_t>*> sets{&prediction};
    if (ground_truth) sets.push_back(ground_truth);
    rows.push_back(legend(views_row.width(), sets, config, options.text_scale));
  }
  return aboveEachOther(rows, kStrip);
}

}  // namespace pls4d::render
