// pls4d render: bird's-eye-view pictures of predictions (and ground truth beside them), one PNG
// per frame (libs/render).
#include <spdlog/spdlog.h>

#include <chrono>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "commands.hpp"
#include "pls4d/core/error.hpp"
#include "pls4d/core/label_config.hpp"
#include "pls4d/kitti/sequence.hpp"
#include "pls4d/render/frame_picture.hpp"
#include "pls4d/render/png.hpp"

namespace pls4d::cli {
namespace {

namespace fs = std::filesystem;

struct RenderArgs {
  std::string dataset, predictions, sequence, frames, out, data_cfg;
  double extent = 50.0, resolution = 0.1, progress_every = 2.0;
  int point_size = 2;
  bool no_ground_truth = false, no_legend = false;
};

std::size_t parseFrameNumber(const std::string& s, const std::string& text) {
  if (s.empty() || s.size() > 9 || s.find_first_not_of("0123456789") != std::string::npos) {
    throw Error(ErrorCode::kInvalidArgument, "--frames", "'" + text + "' is not A-B or A (frame numbers, e.g. 0-99)");
  }
  return std::stoul(s);
}

// "A-B" (inclusive) or "A" -> [first, last]; empty -> the whole sequence. Checked against its size.
std::pair<std::size_t, std::size_t> parseFrames(const std::string& text, const kitti::Sequence& s) {
  if (s.size() == 0) throw Error(ErrorCode::kIo, (s.dir() / "velodyne").string(), "no scans");
  if (text.empty()) return {0, s.size() - 1};
  const auto dash = text.find('-');
  const std::size_t first = parseFrameNumber(text.substr(0, dash), text);
  const std::size_t last = dash == std::string::npos ? first : parseFrameNumber(text.substr(dash + 1), text);
  if (first > last) throw Error(ErrorCode::kInvalidArgument, "--frames", "'" + text + "': first frame after last");
  if (last >= s.size()) {
    throw Error(ErrorCode::kInvalidArgument, "--frames",
                "'" + text + "' outside sequence " + s.id() + ", which has frames 0-" + std::to_string(s.size() - 1));
  }
  return {first, last};
}

int runRender(const RenderArgs& a) {
  const LabelConfig labels = a.data_cfg.empty() ? LabelConfig::loadDefault() : LabelConfig::load(a.data_cfg);
  const std::string id = a.sequence.size() < 2 ? "0" + a.sequence : a.sequence;
  const kitti::Sequence s = kitti::Dataset(a.dataset).sequence(id);
  const auto [first, last] = parseFrames(a.frames, s);
  const bool with_gt = s.hasLabels() && !a.no_ground_truth;
  if (!s.hasLabels() && !a.no_ground_truth) {
    spdlog::info("render: {} has no labels/ folder: predictions only", s.dir().string());
  }
  // Every prediction file first, so that a bad submission fails before any picture is written.
  for (std::size_t i = first; i <= last; ++i) {
    const fs::path p = kitti::predictionPath(a.predictions, id, static_cast<FrameIndex>(i));
    if (!fs::is_regular_file(p)) throw Error(ErrorCode::kIo, p.string(), "missing prediction file");
  }
  render::FramePictureOptions options;
  options.bev.extent_m = a.extent;
  options.bev.resolution_m = a.resolution;
  options.bev.point_size_px = a.point_size;
  options.legend = !a.no_legend;
  try {
    static_cast<void>(render::BevGrid(a.extent, a.resolution));  // fail before reading any scan
  } catch (const Error& e) {
    throw Error(ErrorCode::kInvalidArgument, "--extent/--resolution", e.message());
  }

  const fs::path out_dir = fs::path(a.out) / id;
  const std::size_t total = last - first + 1;
  spdlog::info("render: sequence {}, frames {}-{}, {} into {}", id, kitti::frameName(static_cast<std::uint32_t>(first)),
               kitti::frameName(static_cast<std::uint32_t>(last)),
               with_gt ? "prediction beside ground truth" : "prediction", out_dir.string());
  const auto start = std::chrono::steady_clock::now();
  auto last_report = start;
  for (std::size_t i = first; i <= last; ++i) {
    const PointCloud cloud = s.scan(i);
    const auto pred = kitti::readPrediction(a.predictions, id, static_cast<FrameIndex>(i), cloud.size());
    std::optional<std::vector<std::uint32_t>> gt;
    if (with_gt) gt = s.labels(i);
    const std::string name = kitti::frameName(static_cast<std::uint32_t>(i));
    options.caption = "sequence " + id + "  frame " + name + "  " + std::to_string(cloud.size()) + " points";
    render::writePng(out_dir / (name + ".png"),
                     render::renderFramePicture(cloud, pred, gt ? &*gt : nullptr, labels, options));
    const std::size_t done = i - first + 1;
    const auto now = std::chrono::steady_clock::now();
    if (std::chrono::duration<double>(now - last_report).count() >= a.progress_every && done < total) {
      const double rate = static_cast<double>(done) / std::chrono::duration<double>(now - start).count();
      spdlog::info("render: {}/{} frames, {:.1f} frames/s, about {:.0f} s left", done, total, rate,
                   static_cast<double>(total - done) / rate);
      last_report = now;
    }
  }
  spdlog::info("render: wrote {} pictures to {} in {:.1f} s", total, out_dir.string(),
               std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  return 0;
}

}  // namespace

Command addRenderCommand(CLI::App& parent) {
  auto args = std::make_shared<RenderArgs>();
  CLI::App* app = parent.add_subcommand("render", "bird's-eye-view pictures of predictions beside ground truth (PNG)");
  app->footer(
      "Reads DATASET/sequences/SS/velodyne/NNNNNN.bin, DATASET/sequences/SS/labels/NNNNNN.label (if present) and\n"
      "PREDICTIONS/sequences/SS/predictions/NNNNNN.label, and writes OUT/SS/NNNNNN.png per frame:\n"
      "  a caption line (sequence, frame, points);\n"
      "  left: the prediction seen from above, titled \"prediction\"; right, when the sequence has labels:\n"
      "  the ground truth, titled \"ground truth\". Sensor frame, x forward up the image, y left to the left,\n"
      "  the ego car outlined at the centre, range rings every 10 m. Stuff in the dev kit's color_map colours,\n"
      "  each thing instance in its own colour, drawn over stuff, its id just above it (centred on its\n"
      "  centroid's column); with the defaults, two 1000 x 1000 views (+-50 m at 0.1 m per pixel);\n"
      "  below: a legend of the classes present, most points first.\n"
      "Exit status: 0 written, 2 bad input (the message names the file or option), other non-zero: usage error.\n"
      "Example: pls4d render --dataset /data/kitti --predictions out/08 --sequence 08 --frames 0-99 --out pics\n");
  app->add_option("--dataset", args->dataset, "SemanticKITTI root (ROOT/sequences/SS/velodyne)")->required();
  app->add_option("--predictions", args->predictions, "root of ROOT/sequences/SS/predictions/*.label")->required();
  app->add_option("--sequence", args->sequence, "sequence, e.g. 08 (8 = 08)")->required();
  app->add_option("--frames", args->frames, "frames A-B (inclusive) or A; default: all");
  app->add_option("--out", args->out, "writes OUT/SS/NNNNNN.png")->required();
  app->add_option("--extent", args->extent, "metres shown on each side of the sensor")->capture_default_str();
  app->add_option("--resolution", args->resolution, "metres per pixel")->capture_default_str();
  app->add_option("--point-size", args->point_size, "pixels per point (square)")
      ->capture_default_str()
      ->check(CLI::Range(1, 32));
  app->add_flag("--no-ground-truth", args->no_ground_truth, "the prediction only, even where labels exist");
  app->add_flag("--no-legend", args->no_legend, "no class legend under the views");
  app->add_option("--data-cfg", args->data_cfg, "label config (default config/semantic-kitti.yaml)");
  app->add_option("--progress-every", args->progress_every, "seconds between progress lines")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  return Command{app, [args] {
                   try {
                     return runRender(*args);
                   } catch (const Error&) {
                     throw;
                   } catch (const std::exception& e) {
                     // Filesystem, allocation or library errors: reported like bad input, never a crash.
                     throw Error(ErrorCode::kIo, "pls4d render", e.what());
                   }
                 }};
}

}  // namespace pls4d::cli
