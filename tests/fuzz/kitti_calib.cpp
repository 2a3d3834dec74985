// readCalib (calib.txt) on arbitrary text.
#include "fuzz_support.hpp"
#include "pls4d/kitti/files.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static pls4d::fuzz::InputFile file("kitti_calib", "calib.txt");
  const auto& path = file.write(data, size);
  pls4d::fuzz::expectOnlyPls4dErrors([&] { pls4d::kitti::readCalib(path); });
  return 0;
}
