// loadSynthOptions on arbitrary YAML.
#include "pls4d/synth/synth_options.hpp"
#include "yaml_loader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return pls4d::fuzz::fuzzYamlLoader("yaml_synth", "synth.yaml", data, size,
                                     [](const std::string& path) { pls4d::synth::loadSynthOptions(path); });
}
