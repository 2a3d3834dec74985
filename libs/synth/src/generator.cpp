#include "pls4d/synth/generator.hpp"

#include <chrono>
#include <cstdio>

#include <spdlog/spdlog.h>

#include "pls4d/core/error.hpp"
#include "pls4d/kitti/files.hpp"

namespace pls4d::synth {
namespace {

Pose fromRowMajor(const std::array<double, 12>& m) { return poseFromRowMajor3x4(m); }

kitti::Calibration calibrationOf(const CalibrationOptions& c) {
  kitti::Calibration calib;
  calib.velo_to_cam = fromRowMajor(c.velo_to_cam);
  for (const auto& [name, m] : c.projections) {
    Eigen::Matrix<double, 3, 4> p;
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 4; ++k) p(r, k) = m[static_cast<std::size_t>(r * 4 + k)];
    calib.projections[name] = p;
  }
  return calib;
}

std::string sequenceName(int i) {
  char buf[16];
  std::snprintf(buf, sizeof(buf), "%02d", i);
  return buf;
}

}  // namespace

SequenceGenerator::SequenceGenerator(const SynthOptions& options, SequenceId id)
    : options_(options), id_(std::move(id)), lidar_(options) {
  validate(options_);
  Rng rng(hash64(options_.seed));
  scene_ = buildScene(options_, static_cast<double>(options_.frames) / options_.sensor.rate_hz, rng);
  calibration_ = calibrationOf(options_.calibration);
  origin_ = scene_.sensorPose(0.0);
}

kitti::Frame SequenceGenerator::frame(std::size_t i, Scan* scan_out) {
  if (i >= size()) {
    throw Error(ErrorCode::kInvalidArgument, "SequenceGenerator::frame",
                "frame " + std::to_string(i) + " of a " + std::to_string(size()) + "-frame sequence");
  }
  const double t = time(i);
  const std::uint64_t key = hash64(hash64(options_.seed) ^ (0xA24BAED4963EE407ull * (i + 1)));
  Scan scan = lidar_.scan(scene_, t, key, options_.num_threads);
  kitti::Frame f;
  f.id = {id_, static_cast<FrameIndex>(i)};
  f.pose = origin_.inverse() * scene_.sensorPose(t);
  f.stamp = t;
  f.cloud = scan.cloud;
  f.labels = scan.labels;
  if (scan_out) *scan_out = std::move(scan);
  return f;
}

GeneratedSequence generateSequence(const SynthOptions& options, const SequenceId& id) {
  SequenceGenerator gen(options, id);
  GeneratedSequence seq;
  seq.id = id;
  seq.calibration = gen.calibration();
  seq.objects = gen.scene().objects;
  seq.frames.reserve(gen.size());
  for (std::size_t i = 0; i < gen.size(); ++i) seq.frames.push_back(gen.frame(i));
  return seq;
}

namespace {

std::filesystem::path prepare(const std::filesystem::path& root, const SequenceId& id) {
  const auto dir = root / "sequences" / id;
  std::error_code ec;
  std::filesystem::create_directories(dir / "velodyne", ec);
  if (!ec) std::filesystem::create_directories(dir / "labels", ec);
  if (ec) throw Error(ErrorCode::kIo, dir.string(), "cannot create folder: " + ec.message());
  return dir;
}

void writeFrame(const std::filesystem::path& dir, std::size_t i, const kitti::Frame& f) {
  const auto name = kitti::frameName(static_cast<std::uint32_t>(i));
  kitti::writeScan(dir / "velodyne" / (name + ".bin"), f.cloud);
  kitti::writeLabels(dir / "labels" / (name + ".label"), f.labels);
}

void writeText(const std::filesystem::path& dir, const std::vector<Pose>& lidar_poses, const std::vector<double>& stamps,
               const kitti::Calibration& calib) {
  std::vector<Pose> camera;
  camera.reserve(lidar_poses.size());
  for (const auto& l : lidar_poses) camera.push_back(kitti::cameraPose(l, calib.velo_to_cam));
  kitti::writePoses(dir / "poses.txt", camera);
  kitti::writeTimes(dir / "times.txt", stamps);
  kitti::writeCalib(dir / "calib.txt", calib);
}

}  // namespace

void writeSequence(const std::filesystem::path& root, const GeneratedSequence& sequence) {
  const auto dir = prepare(root, sequence.id);
  std::vector<Pose> poses;
  std::vector<double> stamps;
  for (std::size_t i = 0; i < sequence.frames.size(); ++i) {
    writeFrame(dir, i, sequence.frames[i]);
    poses.push_back(sequence.frames[i].pose);
    stamps.push_back(sequence.frames[i].stamp);
  }
  writeText(dir, poses, stamps, sequence.calibration);
}

SynthSummary writeDataset(const std::filesystem::path& root, const SynthOptions& options, int num_sequences) {
  if (num_sequences < 1 || num_sequences > 100) {
    throw Error(ErrorCode::kInvalidArgument, "writeDataset: num_sequences", "must be in 1..100 (two-digit names)");
  }
  const auto labels = LabelConfig::loadDefault();
  SummaryBuilder summary(labels);
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  auto last_log = start;
  const std::size_t total = static_cast<std::size_t>(num_sequences) * static_cast<std::size_t>(options.frames);
  std::size_t done = 0;
  for (int s = 0; s < num_sequences; ++s) {
    SynthOptions o = options;
    o.seed = options.seed + static_cast<std::uint64_t>(s);
    SequenceGenerator gen(o, sequenceName(s));
    const auto dir = prepare(root, gen.id());
    summary.beginSequence(gen.scene().objects);
    std::vector<Pose> poses;
    std::vector<double> stamps;
    for (std::size_t i = 0; i < gen.size(); ++i) {
      const kitti::Frame f = gen.frame(i);
      writeFrame(dir, i, f);
      poses.push_back(f.pose);
      stamps.push_back(f.stamp);
      summary.addFrame(f.labels);
      ++done;
      const auto now = Clock::now();
      if (now - last_log > std::chrono::seconds(2)) {
        const double secs = std::chrono::duration<double>(now - start).count();
        spdlog::info("synth: sequence {} frame {}/{} ({}/{} total, {:.1f} scans/s)", gen.id(), i + 1, gen.size(), done,
                     total, static_cast<double>(done) / secs);
        last_log = now;
      }
    }
    writeText(dir, poses, stamps, gen.calibration());
    summary.endSequence();
  }
  return summary.finish(std::chrono::duration<double>(Clock::now() - start).count());
}

}  // namespace pls4d::synth
