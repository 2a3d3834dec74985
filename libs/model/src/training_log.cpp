#include "pls4d/model/training_log.hpp"

#include <fstream>

#include <nlohmann/json.hpp>

#include "pls4d/core/error.hpp"

namespace pls4d::model {

TrainingCurves readTrainingLog(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw Error(ErrorCode::kIo, file.string(), "cannot be read");
  TrainingCurves curves;
  std::string line;
  for (std::size_t number = 1; std::getline(in, line); ++number) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::string where = file.string() + ":" + std::to_string(number);
    const auto row = nlohmann::json::parse(line, nullptr, /*allow_exceptions=*/false);
    if (!row.is_object()) throw Error(ErrorCode::kFormat, where, "not a JSON object");
    const auto it = row.find("iteration");
    if (it == row.end() || !it->is_number()) throw Error(ErrorCode::kFormat, where, "no numeric \"iteration\"");
    const double iteration = it->get<double>();
    for (const auto& [key, value] : row.items()) {
      if (key == "iteration" || !value.is_number()) continue;
      auto& c = curves[key];
      c.iteration.push_back(iteration);
      c.value.push_back(value.get<double>());
    }
  }
  if (in.bad()) throw Error(ErrorCode::kIo, file.string(), "read failed");
  return curves;
}

}  // namespace pls4d::model
