// pls4d export: predictions as point clouds that PCL tools (pcl_viewer, pcl::io::loadPCDFile,
// CloudCompare, MeshLab) open, one file per scan: OUT/sequences/NN/NNNNNN.pcd|.ply with fields
// x y z intensity (float32), label (uint32, the .label value), instance (uint32, label >> 16)
// and rgb (float-packed 0x00RRGGBB, the label's colour). Written by PCL's own writers; this file
// is only built into pls4d-pcl, the one binary that links PCL's I/O (and so VTK).
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstring>
#include <exception>
#include <filesystem>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <pcl/PCLPointCloud2.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <spdlog/spdlog.h>

#include "commands.hpp"
#include "sequence_list.hpp"
#include "pls4d/core/error.hpp"
#include "pls4d/core/ids.hpp"
#include "pls4d/core/label_config.hpp"
#include "pls4d/kitti/sequence.hpp"
#include "pls4d/interop/label_colors.hpp"

namespace pls4d::cli {
namespace {

namespace fs = std::filesystem;

struct ExportArgs {
  std::string dataset, predictions, sequences, format = "pcd", out, label_config;
};

enum class Format { kPcd, kPly };

Format parseFormat(const std::string& s) {
  if (s == "pcd") return Format::kPcd;
  if (s == "ply") return Format::kPly;
  throw Error(ErrorCode::kInvalidArgument, "--format", "unknown format '" + s + "' (pcd or ply)");
}

// The file's size in bytes, or an Error naming it.
std::uintmax_t sizeOf(const fs::path& file, const std::string& what) {
  std::error_code ec;
  const auto bytes = fs::file_size(file, ec);
  if (ec) throw Error(ErrorCode::kIo, file.string(), what + " not found or unreadable: " + ec.message());
  return bytes;
}

// Every prediction file is there and has one label per point of its scan, checked from the file
// sizes before anything is written, so a bad --predictions fails in a moment and leaves no
// half-exported sequence.
void checkPredictions(const fs::path& root, const kitti::Sequence& seq) {
  for (std::size_t i = 0; i < seq.size(); ++i) {
    const fs::path pred = kitti::predictionPath(root, seq.id(), static_cast<FrameIndex>(i));
    const auto pred_bytes = sizeOf(pred, "prediction file");
    const auto scan_bytes = sizeOf(seq.scanPath(i), "scan");
    const auto points = scan_bytes / (PointCloud::kStride * sizeof(float));
    if (pred_bytes != points * sizeof(std::uint32_t)) {
      throw Error(ErrorCode::kMismatch, pred.string(),
                  "has " + std::to_string(pred_bytes / sizeof(std::uint32_t)) + " labels (" +
                      std::to_string(pred_bytes) + " bytes) but the scan " + seq.scanPath(i).string() + " has " +
                      std::to_string(points) + " points");
    }
  }
}

// Field layout of the exported clouds: the .bin's four floats, then the label, its instance part
// and the colour. 28 bytes per point.
constexpr std::uint32_t kPointStep = 28;

pcl::PCLPointCloud2 makeCloud(const PointCloud& scan, const std::vector<std::uint32_t>& labels,
                              const LabelConfig& config) {
  pcl::PCLPointCloud2 cloud;
  const auto field = [](const char* name, std::uint32_t offset, std::uint8_t type) {
    pcl::PCLPointField f;
    f.name = name;
    f.offset = offset;
    f.datatype = type;
    f.count = 1;
    return f;
  };
  using F = pcl::PCLPointField;
  cloud.fields = {field("x", 0, F::FLOAT32),       field("y", 4, F::FLOAT32),        field("z", 8, F::FLOAT32),
                  field("intensity", 12, F::FLOAT32), field("label", 16, F::UINT32), field("instance", 20, F::UINT32),
                  field("rgb", 24, F::FLOAT32)};
  cloud.height = 1;
  cloud.width = static_cast<std::uint32_t>(scan.size());
  cloud.point_step = kPointStep;
  cloud.row_step = kPointStep * cloud.width;
  cloud.is_bigendian = false;
  cloud.is_dense = true;  // the scan reader rejects non-finite points
  cloud.data.resize(static_cast<std::size_t>(cloud.row_step));
  const float* xyzr = scan.data();
  std::uint8_t* out = cloud.data.data();
  for (std::size_t i = 0; i < scan.size(); ++i, xyzr += PointCloud::kStride, out += kPointStep) {
    const std::uint32_t tail[3] = {labels[i], instanceOf(labels[i]), interop::labelColorRgb(labels[i], config)};
    std::memcpy(out, xyzr, 4 * sizeof(float));  // little-endian hosts, as the cloud says
    std::memcpy(out + 16, tail, sizeof tail);    // rgb: the colour's bits as the float PCL reads
  }
  return cloud;
}

// PCL writes the temporary file; the rename makes the scan's file appear complete or not at all.
void writeCloud(const fs::path& file, const pcl::PCLPointCloud2& cloud, Format format) {
  const fs::path tmp = file.parent_path() / ("." + file.filename().string() + ".tmp" + std::to_string(::getpid()));
  int rc = -1;
  std::string reason;
  try {
    if (format == Format::kPcd) {
      rc = pcl::PCDWriter().writeBinary(tmp.string(), cloud);
    } else {
      // No camera element: viewers other than PCL's do not expect one.
      rc = pcl::PLYWriter().writeBinary(tmp.string(), cloud, Eigen::Vector4f::Zero(), Eigen::Quaternionf::Identity(),
                                        false);
    }
  } catch (const std::exception& e) {
    reason = e.what();
  }
  std::error_code ec;
  if (rc != 0) {
    fs::remove(tmp, ec);
    throw Error(ErrorCode::kIo, file.string(),
                "cannot write: " + (reason.empty() ? "PCL's writer returned " + std::to_string(rc) : reason));
  }
  fs::rename(tmp, file, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw Error(ErrorCode::kIo, file.string(), "cannot replace: " + ec.message());
  }
}

int runExport(const ExportArgs& args) {
  const Format format = parseFormat(args.format);
  const std::string extension = format == Format::kPcd ? ".pcd" : ".ply";
  const LabelConfig config = args.label_config.empty() ? LabelConfig::loadDefault() : LabelConfig::load(args.label_config);
  const kitti::Dataset dataset(args.dataset);
  const auto ids = args.sequences.empty() ? dataset.sequenceIds() : parseSequences(args.sequences);
  std::vector<kitti::Sequence> sequences;
  for (const auto& id : ids) {
    sequences.push_back(dataset.sequence(id));
    checkPredictions(args.predictions, sequences.back());
  }
  const auto t_start = std::chrono::steady_clock::now();
  auto last_log = t_start;
  std::size_t files = 0;
  for (const auto& seq : sequences) {
    const fs::path dir = fs::path(args.out) / "sequences" / seq.id();
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) throw Error(ErrorCode::kIo, dir.string(), "cannot create the folder: " + ec.message());
    for (std::size_t i = 0; i < seq.size(); ++i) {
      const auto frame = static_cast<FrameIndex>(i);
      const PointCloud scan = seq.scan(i);
      const auto labels = kitti::readPrediction(args.predictions, seq.id(), frame, scan.size());
      writeCloud(dir / (kitti::frameName(frame) + extension), makeCloud(scan, labels, config), format);
      ++files;
      const auto now = std::chrono::steady_clock::now();
      if (now - last_log > std::chrono::seconds(5) || i + 1 == seq.size()) {
        spdlog::info("export: sequence {} frame {}/{}: {} points", seq.id(), i + 1, seq.size(), scan.size());
        last_log = now;
      }
    }
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  spdlog::info("export: {} {} files in {:.1f} s under {}", files, extension.substr(1), seconds,
               (fs::path(args.out) / "sequences").string());
  return 0;
}

}  // namespace

Command addExportCommand(CLI::App& parent) {
  auto args = std::make_shared<ExportArgs>();
  CLI::App* app = parent.add_subcommand(
      "export", "Write predictions as PCD or PLY point clouds (x y z intensity label instance rgb), one per scan");
  app->add_option("--dataset", args->dataset, "SemanticKITTI-layout root (ROOT/sequences/NN/velodyne)")->required();
  app->add_option("--predictions", args->predictions, "predictions root (P/sequences/NN/predictions/NNNNNN.label)")
      ->required();
  app->add_option("--sequences", args->sequences, "comma-separated sequence names (default: all of --dataset)");
  app->add_option("--format", args->format, "pcd (binary) or ply (binary little-endian)")->capture_default_str();
  app->add_option("--out", args->out, "output root: OUT/sequences/NN/NNNNNN.pcd|.ply")->required();
  app->add_option("--label-config", args->label_config, "label config (default config/semantic-kitti.yaml)");
  return {app, [args] { return runExport(*args); }};
}

}  // namespace pls4d::cli
