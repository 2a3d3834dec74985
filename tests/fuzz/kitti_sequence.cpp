// Sequence::open and every per-frame read on a sequence folder made from the input: sections
// separated by "----\n" are calib.txt, poses.txt, times.txt, then .bin and .label of frames
// 0, 1, 2 (an empty section leaves that file out), so the readers meet each other's counts.
#include <string_view>

#include "fuzz_support.hpp"
#include "pls4d/kitti/sequence.hpp"

namespace {

std::vector<std::string_view> sections(const std::uint8_t* data, std::size_t size) {
  const std::string_view all(reinterpret_cast<const char*>(data), size);
  std::vector<std::string_view> out;
  std::size_t begin = 0;
  while (out.size() < 9) {
    const std::size_t end = all.find("----\n", begin);
    out.push_back(all.substr(begin, end == std::string_view::npos ? std::string_view::npos : end - begin));
    if (end == std::string_view::npos) break;
    begin = end + 5;
  }
  return out;
}

void put(const std::filesystem::path& file, std::string_view content) {
  if (content.empty()) return;
  std::filesystem::create_directories(file.parent_path());
  pls4d::fuzz::writeFile(file, reinterpret_cast<const std::uint8_t*>(content.data()), content.size());
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static pls4d::fuzz::ScratchDir scratch("kitti_sequence");
  const auto dir = scratch.path() / "sequences" / "00";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir / "velodyne");
  const auto parts = sections(data, size);
  const char* text_files[] = {"calib.txt", "poses.txt", "times.txt"};
  for (std::size_t i = 0; i < parts.size(); ++i) {
    if (i < 3) {
      put(dir / text_files[i], parts[i]);
    } else {
      const auto frame = pls4d::kitti::frameName(static_cast<std::uint32_t>((i - 3) / 2));
      put((i - 3) % 2 == 0 ? dir / "velodyne" / (frame + ".bin") : dir / "labels" / (frame + ".label"), parts[i]);
    }
  }
  pls4d::fuzz::expectOnlyPls4dErrors([&] {
    const pls4d::kitti::Dataset dataset(scratch.path());
    const auto seq = dataset.sequence("00");
    for (bool identity : {false, true})
      pls4d::fuzz::expectOnlyPls4dErrors([&] { seq.posesForAlignment(identity); });
    for (std::size_t i = 0; i < seq.size(); ++i) {
      pls4d::fuzz::expectOnlyPls4dErrors([&] { seq.frame(i); });
      pls4d::fuzz::expectOnlyPls4dErrors([&] { seq.stamp(i); });
    }
  });
  return 0;
}
