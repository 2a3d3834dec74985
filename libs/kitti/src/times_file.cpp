#include "pls4d/core/error.hpp"
#include "pls4d/kitti/files.hpp"
#include "raw_file.hpp"
#include "text_parsing.hpp"

namespace pls4d::kitti {

std::vector<double> readTimes(const std::filesystem::path& file) {
  const std::string where = file.string();
  const std::string text = detail::readText(file);
  const auto lines = detail::splitLines(text);
  if (lines.empty()) throw Error(ErrorCode::kFormat, where, "empty times file");
  std::vector<double> times;
  times.reserve(lines.size());
  std::vector<double> numbers;
  for (const auto& line : lines) {
    numbers.clear();
    detail::parseNumbers(line.text, where, line.number, numbers);
    if (numbers.size() != 1) {
      throw Error(ErrorCode::kFormat, detail::lineWhere(where, line.number),
                  "expected 1 number (seconds), found " + std::to_string(numbers.size()));
    }
    times.push_back(numbers[0]);
  }
  return times;
}

void writeTimes(const std::filesystem::path& file, const std::vector<double>& times) {
  std::string text;
  text.reserve(times.size() * 24);
  for (double t : times) {
    detail::appendNumber(text, t);
    text += '\n';
  }
  detail::writeBytes(file, text.data(), text.size());
}

}  // namespace pls4d::kitti
