#pragma once
// The body of every YAML option loader's target: the input becomes the file the loader reads.
#include <string>

#include "fuzz_support.hpp"

namespace pls4d::fuzz {

// One static file per loader (Load is each target's own lambda type).
template <typename Load>
int fuzzYamlLoader(const char* target, const char* file_name, const std::uint8_t* data, std::size_t size,
                   Load load) {
  static InputFile file(target, file_name);
  const std::string& path = file.write(data, size);
  expectOnlyPls4dErrors([&] { load(path); });
  return 0;
}

}  // namespace pls4d::fuzz
