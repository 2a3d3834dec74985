#include <algorithm>
#include <system_error>

#include "pls4d/core/error.hpp"
#include "pls4d/kitti/sequence.hpp"

namespace pls4d::kitti {
namespace fs = std::filesystem;

Dataset::Dataset(fs::path root) : root_(std::move(root)) {
  if (!fs::is_directory(root_ / "sequences")) {
    throw Error(ErrorCode::kIo, root_.string(), "not a SemanticKITTI root: no sequences/ folder");
  }
}

std::vector<SequenceId> Dataset::sequenceIds() const {
  std::vector<SequenceId> ids;
  std::error_code ec;
  fs::directory_iterator it(root_ / "sequences", ec);
  if (ec) throw Error(ErrorCode::kIo, (root_ / "sequences").string(), "cannot list folder: " + ec.message());
  for (const auto& entry : it) {
    if (entry.is_directory()) ids.push_back(entry.path().filename().string());
  }
  std::sort(ids.begin(), ids.end());
  return ids;
}

Sequence Dataset::sequence(const SequenceId& id) const { return sequence(id, ScanReadOptions{}); }

Sequence Dataset::sequence(const SequenceId& id, const ScanReadOptions& scan_options) const {
  const fs::path dir = root_ / "sequences" / id;
  if (id.empty() || !fs::is_directory(dir)) {
    throw Error(ErrorCode::kIo, dir.string(), "sequence '" + id + "' not found under " + root_.string());
  }
  return Sequence::open(dir, scan_options);
}

}  // namespace pls4d::kitti
