// LabelConfig::load on arbitrary YAML.
#include "pls4d/core/label_config.hpp"
#include "yaml_loader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return pls4d::fuzz::fuzzYamlLoader("yaml_label_config", "semantic-kitti.yaml", data, size,
                                     [](const std::string& path) { pls4d::LabelConfig::load(path); });
}
