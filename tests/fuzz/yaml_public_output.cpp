// loadPublicOutputOptions on arbitrary YAML.
#include "pls4d/interop/public_output_options.hpp"
#include "yaml_loader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return pls4d::fuzz::fuzzYamlLoader("yaml_public_output", "public_output.yaml", data, size,
                                     [](const std::string& path) { pls4d::interop::loadPublicOutputOptions(path); });
}
