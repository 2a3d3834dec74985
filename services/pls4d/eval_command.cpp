// pls4d eval: scores predictions against SemanticKITTI ground truth (LSTQ, PQ, MOTSA/PTQ).
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

#include <spdlog/spdlog.h>

#include "commands.hpp"
#include "pls4d/core/error.hpp"
#include "pls4d/core/label_config.hpp"
#include "pls4d/kitti/sequence.hpp"
#include "pls4d/metrics/evaluator.hpp"
#include "pls4d/metrics/report.hpp"

namespace pls4d::cli {
namespace {

namespace fs = std::filesystem;

struct EvalArgs {
  std::string dataset, predictions, sequences, split, data_cfg, metrics_cfg, metrics = "lstq,pq,mots", format = "text",
                                                                             output;
  int min_inst_points = -1;
};

std::vector<std::string> splitList(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string w; std::getline(ss, w, ',');)
    if (!w.empty()) out.push_back(w.size() < 2 ? "0" + w : w);
  return out;
}

std::size_t countLabelFiles(const fs::path& dir) {
  std::size_t n = 0;
  if (!fs::is_directory(dir)) return 0;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".label") ++n;
  return n;
}

int runEval(const EvalArgs& a) {
  const LabelConfig labels = a.data_cfg.empty() ? LabelConfig::loadDefault() : LabelConfig::load(a.data_cfg);
  metrics::MetricsOptions options =
      a.metrics_cfg.empty() ? metrics::loadDefaultMetricsOptions() : metrics::loadMetricsOptions(a.metrics_cfg);
  if (a.min_inst_points >= 0) options.min_inst_points = static_cast<std::uint32_t>(a.min_inst_points);
  metrics::Evaluator ev(labels, options, metrics::MetricSet::parse(a.metrics));

  const kitti::Dataset dataset(a.dataset);
  const auto seqs = a.sequences.empty() ? labels.split(a.split.empty() ? "valid" : a.split) : splitList(a.sequences);
  std::vector<kitti::Sequence> opened;
  std::size_t total = 0;
  for (const auto& id : seqs) {
    opened.push_back(dataset.sequence(id));
    const auto& s = opened.back();
    if (!s.hasLabels()) throw Error(ErrorCode::kMismatch, (s.dir() / "labels").string(), "ground-truth labels missing");
    const fs::path pred_dir = fs::path(a.predictions) / "sequences" / id / "predictions";
    const std::size_t n = countLabelFiles(pred_dir);
    if (n != s.size()) {
      throw Error(ErrorCode::kMismatch, pred_dir.string(),
                  std::to_string(n) + " prediction files for " + std::to_string(s.size()) + " frames");
    }
    total += s.size();
  }
  const auto start = std::chrono::steady_clock::now();
  auto last_report = start;
  std::size_t done = 0;
  for (const auto& s : opened) {
    for (std::size_t i = 0; i < s.size(); ++i) {
      const auto gt = s.labels(i);
      const auto pred = kitti::readPrediction(a.predictions, s.id(), static_cast<FrameIndex>(i), gt.size());
      ev.addFrame(s.id(), gt, pred, s.labelPath(i).string(),
                  kitti::predictionPath(a.predictions, s.id(), static_cast<FrameIndex>(i)).string());
      ++done;
      const auto now = std::chrono::steady_clock::now();
      if (now - last_report > std::chrono::seconds(2)) {  // progress only on long runs
        spdlog::info("eval: {}/{} frames (sequence {})", done, total, s.id());
        last_report = now;
      }
    }
  }
  const auto summary = ev.summary();
  std::string text;
  if (a.format == "json") text = metrics::toJson(summary).dump(2) + "\n";
  else if (a.format == "markdown") text = metrics::formatMarkdown(summary);
  else text = metrics::formatText(summary);
  if (a.output.empty()) {
    std::cout << text;
  } else {
    std::ofstream out(a.output);
    if (!out || !(out << text)) throw Error(ErrorCode::kIo, a.output, "cannot write the report");
  }
  return 0;
}

}  // namespace

Command addEvalCommand(CLI::App& parent) {
  auto args = std::make_shared<EvalArgs>();
  CLI::App* app = parent.add_subcommand("eval", "score predictions: LSTQ, single-scan PQ, MOTSA/PTQ");
  app->add_option("--dataset", args->dataset, "SemanticKITTI root (ROOT/sequences/NN/labels)")->required();
  app->add_option("--predictions", args->predictions, "root of ROOT/sequences/NN/predictions/*.label")->required();
  auto* seq = app->add_option("--sequences", args->sequences, "comma-separated sequences, e.g. 08,09");
  app->add_option("--split", args->split, "split of the data config (train, valid, test); default valid")
      ->excludes(seq);
  app->add_option("--data-cfg", args->data_cfg, "label config (default config/semantic-kitti.yaml)");
  app->add_option("--config", args->metrics_cfg, "metrics options (default config/metrics.yaml)");
  app->add_option("--min-inst-points", args->min_inst_points, "LSTQ: ground-truth segments need more points")
      ->check(CLI::NonNegativeNumber);
  app->add_option("--metrics", args->metrics, "any of lstq,pq,mots");
  app->add_option("--format", args->format, "text, json or markdown")->check(CLI::IsMember({"text", "json", "markdown"}));
  app->add_option("--output", args->output, "write the report here instead of stdout");
  return Command{app, [args] { return runEval(*args); }};
}

}  // namespace pls4d::cli
