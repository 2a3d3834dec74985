#pragma once
#include <string>
#include <vector>

namespace pls4d::cli {

// --sequences "8,09" -> {"08", "09"}. Empty or repeated entries are errors (Error naming
// --sequences): a repeated sequence would be scored or written twice.
std::vector<std::string> parseSequences(const std::string& list);

}  // namespace pls4d::cli
