// loadArchitecture on arbitrary YAML.
#include "pls4d/model/architecture.hpp"
#include "yaml_loader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return pls4d::fuzz::fuzzYamlLoader("yaml_architecture", "cpu_small.yaml", data, size,
                                     [](const std::string& path) { pls4d::model::loadArchitecture(path); });
}
