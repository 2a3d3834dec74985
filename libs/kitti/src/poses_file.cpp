#include <algorithm>
#include <array>

#include "pls4d/core/error.hpp"
#include "pls4d/kitti/files.hpp"
#include "raw_file.hpp"
#include "text_parsing.hpp"

namespace pls4d::kitti {

std::vector<Pose> readPoses(const std::filesystem::path& file) {
  const std::string where = file.string();
  const std::string text = detail::readText(file);
  const auto lines = detail::splitLines(text);
  if (lines.empty()) throw Error(ErrorCode::kFormat, where, "empty poses file");
  std::vector<Pose> poses;
  poses.reserve(lines.size());
  std::vector<double> numbers;
  numbers.reserve(12);
  for (const auto& line : lines) {
    numbers.clear();
    detail::parseNumbers(line.text, where, line.number, numbers);
    if (numbers.size() != 12) {
      throw Error(ErrorCode::kFormat, detail::lineWhere(where, line.number),
                  "expected 12 numbers (3x4 row-major pose), found " + std::to_string(numbers.size()));
    }
    std::array<double, 12> m{};
    std::copy(numbers.begin(), numbers.end(), m.begin());
    poses.push_back(poseFromRowMajor3x4(m));
  }
  return poses;
}

void writePoses(const std::filesystem::path& file, const std::vector<Pose>& poses) {
  std::string text;
  text.reserve(poses.size() * 12 * 24);
  for (const Pose& pose : poses) {
    const auto m = poseToRowMajor3x4(pose);
    for (std::size_t k = 0; k < m.size(); ++k) {
      if (k > 0) text += ' ';
      detail::appendNumber(text, m[k]);
    }
    text += '\n';
  }
  detail::writeBytes(file, text.data(), text.size());
}

}  // namespace pls4d::kitti
