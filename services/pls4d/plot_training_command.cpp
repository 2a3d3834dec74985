// pls4d plot-training: the loss and validation curves of OUT/train_log.jsonl (pls4d train) as
// two PNG line charts, so that a long training can be watched while it runs.
#include <spdlog/spdlog.h>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "pls4d/core/error.hpp"
#include "pls4d/model/training_log.hpp"
#include "pls4d/render/line_chart.hpp"
#include "pls4d/render/png.hpp"

namespace pls4d::cli {
namespace {

namespace fs = std::filesystem;

struct PlotTrainingArgs {
  std::string log, out;
};

// The curves whose names `wanted` accepts, in the log's (alphabetical) order.
template <typename Pred>
std::vector<render::LineSeries> series(const model::TrainingCurves& curves, Pred wanted) {
  std::vector<render::LineSeries> out;
  for (const auto& [name, c] : curves)
    if (wanted(name)) out.push_back({name, c.iteration, c.value});
  return out;
}

bool isValidation(const std::string& name) { return name.rfind("val_", 0) == 0; }

int runPlotTraining(const PlotTrainingArgs& a) {
  fs::path log = a.log;
  if (fs::is_directory(log)) log /= "train_log.jsonl";
  const model::TrainingCurves curves = model::readTrainingLog(log);
  // Loss terms on a log scale (they span decades); the scores (0..1) on a linear one.
  const auto losses = series(curves, [](const std::string& n) { return !isValidation(n) && n != "it_per_s"; });
  const auto scores = series(curves, isValidation);
  if (losses.empty() && scores.empty()) throw Error(ErrorCode::kFormat, log.string(), "no loss or validation rows");
  const fs::path out = a.out.empty() ? log.parent_path() : fs::path(a.out);
  fs::create_directories(out);
  struct Picture {
    const char* file;
    const char* title;
    const std::vector<render::LineSeries>& series;
    bool log_y;
  };
  for (const Picture& p : {Picture{"losses.png", "training losses (log scale)", losses, true},
                           Picture{"validation.png", "validation scores", scores, false}}) {
    if (p.series.empty()) {
      spdlog::info("plot-training: no {} in {}, {} not written", p.title, log.string(), p.file);
      continue;
    }
    render::LineChartOptions o;
    o.title = p.title;
    o.x_label = "iteration";
    o.log_y = p.log_y;
    render::writePng(out / p.file, render::renderLineChart(p.series, o).image);
    spdlog::info("plot-training: {} ({} curves) -> {}", p.title, p.series.size(), (out / p.file).string());
  }
  return 0;
}

}  // namespace

Command addPlotTrainingCommand(CLI::App& parent) {
  auto args = std::make_shared<PlotTrainingArgs>();
  CLI::App* app = parent.add_subcommand("plot-training", "loss and validation curves of a training (PNG)");
  app->footer(
      "Reads LOG (OUT/train_log.jsonl of pls4d train, or its folder) and writes, to --out (default: LOG's folder):\n"
      "  losses.png: every loss term against the iteration, log scale;\n"
      "  validation.png: every val_* score (S_cls, IoU things/stuff, S_assoc, LSTQ) against the iteration.\n"
      "It can run while the training appends to the log.\n"
      "Exit status: 0 written, 2 bad input (the message names the file and line), other non-zero: usage error.\n"
      "Example: pls4d plot-training out/train-v2\n");
  app->add_option("log", args->log, "train_log.jsonl, or the training's --out folder")->required();
  app->add_option("--out", args->out, "folder for losses.png and validation.png");
  return Command{app, [args] {
                   try {
                     return runPlotTraining(*args);
                   } catch (const Error&) {
                     throw;
                   } catch (const std::exception& e) {
                     throw Error(ErrorCode::kIo, "pls4d plot-training", e.what());
                   }
                 }};
}

}  // namespace pls4d::cli
