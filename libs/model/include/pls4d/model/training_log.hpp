#pragma once
// The training log that `pls4d train` appends to (OUT/train_log.jsonl): one JSON object per
// line, each with an "iteration" and numbers (the loss terms every log_every iterations, the
// val_* scores at each validation). Read back as curves, for plots.
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace pls4d::model {

struct Curve {
  std::vector<double> iteration, value;  // in file order
};

// Every numeric field but "iteration", by name. A resumed training appends to the same file, so
// a curve's iterations may restart; they are kept as written.
using TrainingCurves = std::map<std::string, Curve>;

// Throws pls4d::Error: kIo when the file cannot be read, kFormat naming "FILE:LINE" for a line
// that is not a JSON object with a numeric "iteration" (blank lines are skipped).
TrainingCurves readTrainingLog(const std::filesystem::path& file);

}  // namespace pls4d::model
