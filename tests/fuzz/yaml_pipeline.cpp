// loadPipelineOptions on arbitrary YAML. The files it names are resolved beside it, so the
// shipped ones are copied there: a mutated pipeline.yaml then still reaches the loaders of the
// files it names (and a mutated name reaches their "missing file" errors).
#include "pls4d/pipeline/pipeline_options.hpp"
#include "yaml_loader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static pls4d::fuzz::InputFile file("yaml_pipeline", "pipeline.yaml");
  static const bool copied = [] {
    for (const char* name : {"semantic-kitti.yaml", "volume.yaml", "clustering.yaml", "tracking.yaml"})
      std::filesystem::copy_file(std::filesystem::path(PLS4D_FUZZ_CONFIG_DIR) / name, file.dir() / name,
                                 std::filesystem::copy_options::overwrite_existing);
    return true;
  }();
  (void)copied;
  const std::string& path = file.write(data, size);
  pls4d::fuzz::expectOnlyPls4dErrors([&] { pls4d::pipeline::loadPipelineOptions(path); });
  return 0;
}
