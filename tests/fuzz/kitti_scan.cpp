// readScan (velodyne/NNNNNN.bin) on arbitrary bytes, with both non-finite policies.
#include "fuzz_support.hpp"
#include "pls4d/kitti/files.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static pls4d::fuzz::InputFile file("kitti_scan", "000000.bin");
  const auto& path = file.write(data, size);
  pls4d::fuzz::expectOnlyPls4dErrors([&] { pls4d::kitti::readScan(path); });
  pls4d::fuzz::expectOnlyPls4dErrors([&] {
    std::vector<std::uint32_t> zeroed;
    pls4d::kitti::ScanReadOptions options;
    options.non_finite = pls4d::kitti::NonFinitePolicy::kZero;
    options.zeroed_points = &zeroed;
    const auto cloud = pls4d::kitti::readScan(path, options);
    for (auto i : zeroed) PLS4D_FUZZ_CHECK(i < cloud.size());
  });
  return 0;
}
