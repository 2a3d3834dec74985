#include "text_parsing.hpp"

#include <charconv>
#include <cmath>

#include "pls4d/core/error.hpp"

namespace pls4d::kitti::detail {
namespace {

bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

}  // namespace

std::vector<TextLine> splitLines(std::string_view text) {
  std::vector<TextLine> lines;
  std::size_t start = 0;
  std::size_t number = 1;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(start, end - start);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    lines.push_back({number, line});
    start = end + 1;
    ++number;
  }
  while (!lines.empty()) {
    const std::string_view l = lines.back().text;
    bool blank = true;
    for (char c : l) blank = blank && isSpace(c);
    if (!blank) break;
    lines.pop_back();
  }
  return lines;
}

std::string lineWhere(const std::string& file, std::size_t line) { return file + ":" + std::to_string(line); }

void parseNumbers(std::string_view text, const std::string& file, std::size_t line, std::vector<double>& out) {
  const char* p = text.data();
  const char* const end = p + text.size();
  while (true) {
    while (p < end && isSpace(*p)) ++p;
    if (p == end) return;
    const char* token_end = p;
    while (token_end < end && !isSpace(*token_end)) ++token_end;
    // from_chars rejects a leading '+', which some writers emit; accept it like strtod does.
    const char* first = (*p == '+' && token_end - p > 1) ? p + 1 : p;
    double value = 0.0;
    const auto [ptr, ec] = std::from_chars(first, token_end, value);
    if (ec != std::errc() || ptr != token_end || !std::isfinite(value)) {
      const std::string token(p, token_end);
      const char* what = ec == std::errc::result_out_of_range ? "number out of range"
                         : ec == std::errc() && ptr == token_end ? "non-finite number"
                                                                 : "malformed number";
      throw Error(ErrorCode::kFormat, lineWhere(file, line), std::string(what) + " '" + token + "'");
    }
    out.push_back(value);
    p = token_end;
  }
}

void appendNumber(std::string& out, double value) {
  char buf[32];
  const auto [ptr, ec] = std::to_chars(buf, buf + sizeof(buf), value);
  (void)ec;  // 32 bytes hold any double's shortest form (at most 24 characters)
  out.append(buf, ptr);
}

}  // namespace pls4d::kitti::detail
