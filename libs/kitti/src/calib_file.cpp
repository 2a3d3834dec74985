#include <set>

#include "pls4d/core/error.hpp"
#include "pls4d/kitti/files.hpp"
#include "raw_file.hpp"
#include "text_parsing.hpp"

namespace pls4d::kitti {
namespace {

constexpr const char* kVeloToCam = "Tr";

Eigen::Matrix<double, 3, 4> toMatrix(const std::vector<double>& m) {
  Eigen::Matrix<double, 3, 4> out;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) out(r, c) = m[static_cast<std::size_t>(r * 4 + c)];
  return out;
}

void appendMatrix(std::string& text, const std::string& key, const Eigen::Matrix<double, 3, 4>& m) {
  text += key;
  text += ':';
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) {
      text += ' ';
      detail::appendNumber(text, m(r, c));
    }
  }
  text += '\n';
}

}  // namespace

// Every line is "KEY: 12 numbers" (3x4 row-major); Tr is velodyne to camera 0, any other key
// (P0..P3 in the odometry benchmark) is kept as a projection.
Calibration readCalib(const std::filesystem::path& file) {
  const std::string where = file.string();
  const std::string text = detail::readText(file);
  Calibration calib;
  bool has_tr = false;
  std::set<std::string> seen;
  std::vector<double> numbers;
  for (const auto& line : detail::splitLines(text)) {
    const std::string line_where = detail::lineWhere(where, line.number);
    const std::size_t colon = line.text.find(':');
    if (colon == std::string_view::npos) {
      throw Error(ErrorCode::kFormat, line_where, "expected 'KEY: 12 numbers', found no ':'");
    }
    std::string_view key = line.text.substr(0, colon);
    while (!key.empty() && (key.front() == ' ' || key.front() == '\t')) key.remove_prefix(1);
    while (!key.empty() && (key.back() == ' ' || key.back() == '\t')) key.remove_suffix(1);
    if (key.empty()) throw Error(ErrorCode::kFormat, line_where, "empty key before ':'");
    const std::string name(key);
    if (!seen.insert(name).second) throw Error(ErrorCode::kFormat, line_where, "duplicate key '" + name + "'");
    numbers.clear();
    detail::parseNumbers(line.text.substr(colon + 1), where, line.number, numbers);
    if (numbers.size() != 12) {
      throw Error(ErrorCode::kFormat, line_where,
                  "'" + name + "' needs 12 numbers (3x4 row-major), found " + std::to_string(numbers.size()));
    }
    if (name == kVeloToCam) {
      calib.velo_to_cam = Pose::Identity();
      calib.velo_to_cam.matrix().topRows<3>() = toMatrix(numbers);
      has_tr = true;
    } else {
      calib.projections[name] = toMatrix(numbers);
    }
  }
  if (!has_tr) throw Error(ErrorCode::kFormat, where, "no 'Tr:' line (velodyne to camera 0 transform)");
  return calib;
}

void writeCalib(const std::filesystem::path& file, const Calibration& calib) {
  std::string text;
  for (const auto& [key, m] : calib.projections) {
    if (key == kVeloToCam || key.empty() || key.find(':') != std::string::npos) {
      throw Error(ErrorCode::kInvalidArgument, file.string(), "invalid projection key '" + key + "'");
    }
    appendMatrix(text, key, m);
  }
  appendMatrix(text, kVeloToCam, calib.velo_to_cam.matrix().topRows<3>());
  detail::writeBytes(file, text.data(), text.size());
}

}  // namespace pls4d::kitti
