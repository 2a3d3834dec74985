#include "pls4d/kitti/sequence.hpp"

#include <algorithm>
#include <system_error>

#include <spdlog/spdlog.h>

#include "pls4d/core/error.hpp"

namespace pls4d::kitti {
namespace fs = std::filesystem;
namespace {

constexpr double kDefaultFrameRateHz = 10.0;  // HDL-64E in KITTI

bool allDigits(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

// Frame numbers of the files with `extension` in `folder`, sorted. A file with that extension
// whose name is not a six-digit frame number is an Error: it would otherwise be silently skipped.
std::vector<FrameIndex> listFrames(const fs::path& folder, const std::string& extension) {
  std::vector<FrameIndex> frames;
  std::error_code ec;
  fs::directory_iterator it(folder, ec);
  if (ec) throw Error(ErrorCode::kIo, folder.string(), "cannot list folder: " + ec.message());
  for (const auto& entry : it) {
    const fs::path& p = entry.path();
    if (p.extension() != extension) continue;
    const std::string stem = p.stem().string();
    if (!allDigits(stem) || stem.size() > 9 || frameName(static_cast<FrameIndex>(std::stoul(stem))) != stem) {
      throw Error(ErrorCode::kFormat, p.string(), "file name is not a six-digit frame number");
    }
    frames.push_back(static_cast<FrameIndex>(std::stoul(stem)));
  }
  std::sort(frames.begin(), frames.end());
  return frames;
}

// Throws kMismatch naming the first frame of 0..expected-1 missing from sorted `frames`, or the
// first frame beyond.
void checkFrames(const std::vector<FrameIndex>& frames, std::size_t expected, const fs::path& folder,
                 const std::string& extension) {
  for (std::size_t i = 0; i < expected; ++i) {
    if (i >= frames.size() || frames[i] != i) {
      throw Error(ErrorCode::kMismatch, folder.string(),
                  "frame " + frameName(static_cast<FrameIndex>(i)) + extension + " is missing (frames must be " +
                      "numbered 0.." + std::to_string(expected - 1) + " without gaps)");
    }
  }
  if (frames.size() > expected) {
    throw Error(ErrorCode::kMismatch, folder.string(),
                "frame " + frameName(frames[expected]) + extension + " has no scan in velodyne/ (" +
                    std::to_string(expected) + " scans)");
  }
}

}  // namespace

Sequence Sequence::open(const fs::path& dir, const ScanReadOptions& scan_options) {
  Sequence seq;
  seq.dir_ = dir.filename().empty() ? dir.parent_path() : dir;  // "…/00/" names "00" too
  seq.id_ = seq.dir_.filename().string();
  seq.scan_options_ = scan_options;
  if (!fs::is_directory(seq.dir_)) throw Error(ErrorCode::kIo, seq.dir_.string(), "sequence folder not found");

  const fs::path velodyne = seq.dir_ / "velodyne";
  if (!fs::is_directory(velodyne)) throw Error(ErrorCode::kIo, velodyne.string(), "no velodyne/ folder");
  const auto frames = listFrames(velodyne, ".bin");
  if (frames.empty()) throw Error(ErrorCode::kFormat, velodyne.string(), "no .bin scans");
  // Frames are 0..N-1, so the largest number + 1 is N when there are no gaps.
  seq.num_frames_ = static_cast<std::size_t>(frames.back()) + 1;
  checkFrames(frames, seq.num_frames_, velodyne, ".bin");

  const fs::path labels = seq.dir_ / "labels";
  if (fs::is_directory(labels)) {
    checkFrames(listFrames(labels, ".label"), seq.num_frames_, labels, ".label");
    seq.has_labels_ = true;
  }

  const fs::path calib = seq.dir_ / "calib.txt";
  const fs::path poses = seq.dir_ / "poses.txt";
  if (fs::exists(calib)) {
    seq.calib_ = readCalib(calib);
  } else if (fs::exists(poses)) {
    // Without Tr the poses (camera 0) cannot be turned into LiDAR poses.
    throw Error(ErrorCode::kIo, calib.string(), "missing, but poses.txt needs its Tr to give LiDAR poses");
  }
  if (fs::exists(poses)) {
    const auto camera_poses = readPoses(poses);
    if (camera_poses.size() < seq.num_frames_) {
      throw Error(ErrorCode::kMismatch, poses.string(),
                  "has " + std::to_string(camera_poses.size()) + " poses but the sequence has " +
                      std::to_string(seq.num_frames_) + " frames (first frame without a pose: " +
                      frameName(static_cast<FrameIndex>(camera_poses.size())) + ")");
    }
    const Pose tr_inverse = inverseCalibration(seq.calib_.velo_to_cam);
    seq.lidar_poses_.reserve(seq.num_frames_);
    for (std::size_t i = 0; i < seq.num_frames_; ++i) {
      seq.lidar_poses_.push_back(tr_inverse * camera_poses[i] * seq.calib_.velo_to_cam);
    }
  }

  const fs::path times = seq.dir_ / "times.txt";
  if (fs::exists(times)) {
    seq.times_ = readTimes(times);
    if (seq.times_.size() < seq.num_frames_) {
      throw Error(ErrorCode::kMismatch, times.string(),
                  "has " + std::to_string(seq.times_.size()) + " times but the sequence has " +
                      std::to_string(seq.num_frames_) + " frames");
    }
    seq.times_.resize(seq.num_frames_);
  }
  spdlog::debug("{}: {} frames, labels {}, poses {}, times {}", seq.dir_.string(), seq.num_frames_,
                seq.has_labels_, seq.hasPoses(), !seq.times_.empty());
  return seq;
}

namespace {
void checkIndex(std::size_t i, std::size_t size, const fs::path& dir) {
  if (i >= size) {
    throw Error(ErrorCode::kInvalidArgument, dir.string(),
                "frame " + std::to_string(i) + " out of range (" + std::to_string(size) + " frames)");
  }
}
}  // namespace

fs::path Sequence::scanPath(std::size_t i) const {
  return dir_ / "velodyne" / (frameName(static_cast<FrameIndex>(i)) + ".bin");
}

fs::path Sequence::labelPath(std::size_t i) const {
  return dir_ / "labels" / (frameName(static_cast<FrameIndex>(i)) + ".label");
}

PointCloud Sequence::scan(std::size_t i) const {
  checkIndex(i, num_frames_, dir_);
  return readScan(scanPath(i), scan_options_);
}

std::vector<std::uint32_t> Sequence::labels(std::size_t i) const {
  checkIndex(i, num_frames_, dir_);
  if (!has_labels_) throw Error(ErrorCode::kInvalidArgument, dir_.string(), "sequence has no labels/ folder");
  // The scan's point count from its size: the labels are checked without reading the scan.
  std::error_code ec;
  const auto scan_bytes = fs::file_size(scanPath(i), ec);
  if (ec) throw Error(ErrorCode::kIo, scanPath(i).string(), "cannot stat: " + ec.message());
  // A truncated scan is the scan's fault, not the labels': say so before counting labels.
  constexpr std::size_t kPointBytes = PointCloud::kStride * sizeof(float);
  if (scan_bytes % kPointBytes != 0) {
    throw Error(ErrorCode::kFormat, scanPath(i).string(),
                "size " + std::to_string(scan_bytes) + " bytes is not a multiple of " + std::to_string(kPointBytes) +
                    " (x, y, z, remission float32): the scan is truncated");
  }
  return readLabels(labelPath(i), static_cast<std::size_t>(scan_bytes / kPointBytes));
}

const Pose& Sequence::pose(std::size_t i) const {
  checkIndex(i, num_frames_, dir_);
  if (lidar_poses_.empty()) throw Error(ErrorCode::kInvalidArgument, dir_.string(), "sequence has no poses.txt");
  return lidar_poses_[i];
}

std::vector<Pose> Sequence::posesForAlignment(bool identity_allowed) const {
  if (hasPoses()) return lidar_poses_;
  if (identity_allowed) return std::vector<Pose>(num_frames_, Pose::Identity());
  throw Error(ErrorCode::kIo, (dir_ / "poses.txt").string(),
              "missing, so the scans cannot be moved into a common frame; pass --identity-poses to treat "
              "the sensor as static (every scan at the origin)");
}

double Sequence::stamp(std::size_t i) const {
  checkIndex(i, num_frames_, dir_);
  return times_.empty() ? static_cast<double>(i) / kDefaultFrameRateHz : times_[i];
}

Frame Sequence::frame(std::size_t i) const {
  Frame f;
  f.id = FrameId{id_, static_cast<FrameIndex>(i)};
  f.cloud = scan(i);
  if (has_labels_) f.labels = readLabels(labelPath(i), f.cloud.size());
  if (hasPoses()) f.pose = lidar_poses_[i];
  f.stamp = stamp(i);
  return f;
}

}  // namespace pls4d::kitti
