// loadVolumeOptions on arbitrary YAML.
#include "pls4d/volume/volume_options.hpp"
#include "yaml_loader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return pls4d::fuzz::fuzzYamlLoader("yaml_volume", "volume.yaml", data, size,
                                     [](const std::string& path) { pls4d::volume::loadVolumeOptions(path); });
}
