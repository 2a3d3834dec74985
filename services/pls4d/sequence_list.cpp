#include "sequence_list.hpp"

#include <set>
#include <sstream>

#include "pls4d/core/error.hpp"

namespace pls4d::cli {

std::vector<std::string> parseSequences(const std::string& list) {
  std::vector<std::string> out;
  std::set<std::string> seen;
  std::stringstream ss(list);
  for (std::string w; std::getline(ss, w, ',');) {
    w.erase(0, w.find_first_not_of(" \t"));  // "08, 09" as "08,09"
    w.erase(w.find_last_not_of(" \t") + 1);
    if (w.empty()) continue;
    if (w.size() < 2) w = "0" + w;
    if (!seen.insert(w).second) throw Error(ErrorCode::kInvalidArgument, "--sequences", "sequence " + w + " listed twice");
    out.push_back(w);
  }
  if (out.empty()) throw Error(ErrorCode::kInvalidArgument, "--sequences", "no sequence in '" + list + "'");
  return out;
}

}  // namespace pls4d::cli
