#include "pls4d/interop/label_colors.hpp"

#include <cmath>
#include <cstring>

namespace pls4d::interop {

std::uint32_t instanceColorRgb(std::uint32_t instance_id) {
  // Golden-ratio hue steps keep consecutive ids far apart on the colour wheel; full saturation
  // and value so that instances stand out against the dev kit's darker stuff colours.
  const double hue = std::fmod(static_cast<double>(instance_id) * 0.618033988749895, 1.0) * 6.0;
  const int sector = static_cast<int>(hue) % 6;
  const double f = hue - std::floor(hue);
  const double s = 0.85, v = 1.0;
  const double p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
  double r = v, g = t, b = p;
  switch (sector) {
    case 0: r = v, g = t, b = p; break;
    case 1: r = q, g = v, b = p; break;
    case 2: r = p, g = v, b = t; break;
    case 3: r = p, g = q, b = v; break;
    case 4: r = t, g = p, b = v; break;
    default: r = v, g = p, b = q; break;
  }
  const auto byte = [](double c) { return static_cast<std::uint32_t>(std::lround(c * 255.0)); };
  return (byte(r) << 16) | (byte(g) << 8) | byte(b);
}

std::uint32_t labelColorRgb(std::uint32_t label, const LabelConfig& config) {
  const std::uint32_t raw = label & 0xFFFFu;
  const std::uint32_t instance = label >> 16;
  if (instance != 0 && config.isThing(config.toLearning(raw))) return instanceColorRgb(instance);
  const auto bgr = config.colorBgr(raw);
  return (static_cast<std::uint32_t>(bgr[2]) << 16) | (static_cast<std::uint32_t>(bgr[1]) << 8) | bgr[0];
}

float packRgbAsFloat(std::uint32_t rgb) {
  float f;
  std::memcpy(&f, &rgb, sizeof f);
  return f;
}

}  // namespace pls4d::interop
