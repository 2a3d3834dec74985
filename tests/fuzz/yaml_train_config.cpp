// loadTrainConfig on arbitrary YAML.
#include "pls4d/model/train_config.hpp"
#include "yaml_loader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return pls4d::fuzz::fuzzYamlLoader("yaml_train_config", "train.yaml", data, size,
                                     [](const std::string& path) { pls4d::model::loadTrainConfig(path); });
}
