#pragma once
// Line and number parsing for the KITTI text files. std::from_chars instead of iostreams: it is
// locale independent, exact (correctly rounded) and several times faster per number.
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace pls4d::kitti::detail {

struct TextLine {
  std::size_t number = 0;  // 1-based, for error messages
  std::string_view text;   // without the line break (and without a trailing '\r')
};

// Splits text into lines; trailing empty lines (a final newline, blank tail) are dropped.
std::vector<TextLine> splitLines(std::string_view text);

// "<file>:<line>" for Error's `where`.
std::string lineWhere(const std::string& file, std::size_t line);

// Parses whitespace-separated finite numbers, appending them to `out`. Throws kFormat naming
// lineWhere(file, line) and the offending token for anything that is not a finite number (the
// location text is only built on error: it would cost more than the numbers).
void parseNumbers(std::string_view text, const std::string& file, std::size_t line, std::vector<double>& out);

// Shortest decimal text that reads back to exactly `value` (std::to_chars).
void appendNumber(std::string& out, double value);

}  // namespace pls4d::kitti::detail
