#include "scored_inputs.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <map>

#include "pls4d/kitti/files.hpp"

namespace pls4d::metrics_sink {

std::filesystem::path ScoredInputs::file(const SequenceId& sequence, FrameIndex frame, const char* kind) const {
  char name[32];
  std::snprintf(name, sizeof(name), "%06u.%s", frame, kind);
  return folder_ / sequence / name;
}

bool ScoredInputs::hasTruth(const SequenceId& sequence, FrameIndex frame) const {
  return enabled() && std::filesystem::exists(file(sequence, frame, "truth"));
}

bool ScoredInputs::hasPrediction(const SequenceId& sequence, FrameIndex frame) const {
  return enabled() && std::filesystem::exists(file(sequence, frame, "prediction"));
}

void ScoredInputs::addTruth(const SequenceId& sequence, FrameIndex frame, const std::vector<std::uint32_t>& labels) const {
  if (enabled()) kitti::writeLabels(file(sequence, frame, "truth"), labels);
}

void ScoredInputs::addPrediction(const SequenceId& sequence, FrameIndex frame,
                                 const std::vector<std::uint32_t>& labels) const {
  if (enabled()) kitti::writeLabels(file(sequence, frame, "prediction"), labels);
}

SequenceId ScoredInputs::replay(const Visit& truth, const Visit& prediction) const {
  if (!enabled() || !std::filesystem::is_directory(folder_)) return {};
  SequenceId last;
  std::filesystem::file_time_type newest{};
  for (const auto& seq_dir : std::filesystem::directory_iterator(folder_)) {
    if (!seq_dir.is_directory()) continue;
    const SequenceId sequence = seq_dir.path().filename().string();
    std::map<std::string, std::filesystem::path> files;  // sorted by frame
    for (const auto& f : std::filesystem::directory_iterator(seq_dir.path())) files[f.path().filename().string()] = f.path();
    for (const auto& [name, path] : files) {
      const auto dot = name.find('.');
      if (dot == 0 || dot == std::string::npos ||
          !std::all_of(name.begin(), name.begin() + static_cast<std::ptrdiff_t>(dot), ::isdigit)) {
        continue;  // e.g. the temporary file of a write a crash interrupted
      }
      const auto frame = static_cast<FrameIndex>(std::stoul(name.substr(0, dot)));
      const std::string kind = name.substr(dot + 1);
      if (kind == "truth") truth(sequence, frame, kitti::readLabels(path));
      if (kind == "prediction") {
        prediction(sequence, frame, kitti::readLabels(path));
        const auto t = std::filesystem::last_write_time(path);
        if (last.empty() || t > newest) last = sequence, newest = t;
      }
    }
  }
  return last;
}

}  // namespace pls4d::metrics_sink
