// readCheckpointInfo and loadCheckpoint (LibTorch archives) on arbitrary bytes. A c10::Error
// or any other exception that escapes is a finding: the loaders promise pls4d::Error.
//
// The seed, a checkpoint of a very small network, is written at build time by this binary:
// PLS4D_FUZZ_WRITE_SEED=FILE makes LLVMFuzzerInitialize save it there and exit.
#include <c10/util/Logging.h>

#include <cstdlib>
#include <string>

#include "fuzz_support.hpp"
#include "pls4d/model/checkpoint.hpp"

namespace {

// The smallest network parseArchitecture accepts, so that the seed is a few kilobytes.
const char* const kSeedArchitecture = R"(architecture:
  format_version: 1
  in_features: 2
  num_classes: 19
  first_grid: 0.25
  conv_radius: 2.5
  kernel_extent: 1.2
  kernel_points: 15
  max_neighbors: [8]
  first_features: 4
  encoder: [simple]
  feature_dim: 4
  head_features: 4
  embedding_dim: 2
  bn_momentum: 0.02
  leaky_slope: 0.1
  variance_epsilon: 0.001
)";

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  // Every c10::Error symbolises a backtrace (dladdr per frame): without this that is most of a
  // failed parse's time. The loader reports what_without_backtrace(), so nothing tested is lost.
  c10::SetStackTraceFetcher([] { return std::string(); });
  if (const char* seed = std::getenv("PLS4D_FUZZ_WRITE_SEED")) {
    pls4d::model::PanopticNet net(pls4d::model::parseArchitecture(kSeedArchitecture, "fuzz seed"));
    pls4d::model::saveCheckpoint(seed, net, "{\"seed\": true}");
    std::exit(0);
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static pls4d::fuzz::InputFile file("checkpoint", "model.pt");
  const auto& path = file.write(data, size);
  // loadCheckpoint reads the archive as readCheckpointInfo does, then builds the network: one
  // LibTorch parse per input instead of two (the parse is nearly all of an input's time).
  pls4d::fuzz::expectOnlyPls4dErrors([&] {
    pls4d::model::loadCheckpoint(path);
    pls4d::model::readCheckpointInfo(path);  // only for the rare input that loads
  });
  return 0;
}
