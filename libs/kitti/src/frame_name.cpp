#include <cstdio>

#include "pls4d/kitti/files.hpp"

namespace pls4d::kitti {

std::string frameName(std::uint32_t frame) {
  char buf[16];
  std::snprintf(buf, sizeof(buf), "%06u", static_cast<unsigned>(frame));
  return buf;
}

}  // namespace pls4d::kitti
