// loadIngestOptions on arbitrary YAML.
#include "ingest_options.hpp"
#include "yaml_loader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return pls4d::fuzz::fuzzYamlLoader("yaml_ingest", "scan_ingest.yaml", data, size,
                                     [](const std::string& path) { pls4d::scan_ingest::loadIngestOptions(path); });
}
