#pragma once
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "pls4d/metrics/evaluator.hpp"

namespace pls4d::metrics {

// Machine-readable summary; undefined values (0/0, e.g. S_assoc without ground-truth tubes)
// are null.
nlohmann::json toJson(const EvalSummary& summary);
// Human-readable tables (values in percent, as the paper's tables).
std::string formatText(const EvalSummary& summary);
std::string formatMarkdown(const EvalSummary& summary);

// A report as two files, `base`.json (machine-readable) and `base`.txt (the tables), each
// written atomically (pls4d/core/atomic_file.hpp). Throws pls4d::Error (kIo) naming the file.
void writeReportFiles(const std::filesystem::path& base, const nlohmann::json& json, const std::string& text);

}  // namespace pls4d::metrics
