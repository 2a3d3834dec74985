// readLabels (labels/NNNNNN.label) on arbitrary bytes, without and with an expected count.
#include "fuzz_support.hpp"
#include "pls4d/kitti/files.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static pls4d::fuzz::InputFile file("kitti_labels", "000000.label");
  const auto& path = file.write(data, size);
  pls4d::fuzz::expectOnlyPls4dErrors([&] {
    const auto labels = pls4d::kitti::readLabels(path);
    PLS4D_FUZZ_CHECK(labels.size() * 4 == size);  // accepted only as whole labels
  });
  // The count a scan would give: right for whole files, off by one otherwise.
  pls4d::fuzz::expectOnlyPls4dErrors([&] { pls4d::kitti::readLabels(path, size / 4 + (size & 1)); });
  return 0;
}
