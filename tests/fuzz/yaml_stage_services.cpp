// loadStageServiceOptions on arbitrary YAML.
#include "pls4d/service/stage_service_options.hpp"
#include "yaml_loader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return pls4d::fuzz::fuzzYamlLoader("yaml_stage_services", "stage_services.yaml", data, size,
                                     [](const std::string& path) { pls4d::service::loadStageServiceOptions(path); });
}
