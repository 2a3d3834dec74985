// loadMetricsOptions on arbitrary YAML.
#include "pls4d/metrics/metrics_options.hpp"
#include "yaml_loader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return pls4d::fuzz::fuzzYamlLoader("yaml_metrics", "metrics.yaml", data, size,
                                     [](const std::string& path) { pls4d::metrics::loadMetricsOptions(path); });
}
