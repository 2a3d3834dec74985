// pls4d eval: scores predictions against SemanticKITTI ground truth (LSTQ, PQ, MOTSA/PTQ).
#include <algorithm>
#include <mutex>
#include <chrono>
#include <cmath>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <set>
#include <sstream>
#include <thread>
#include <vector>

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "commands.hpp"
#include "sequence_list.hpp"
#include "pls4d/core/atomic_file.hpp"
#include "pls4d/core/error.hpp"
#include "pls4d/core/label_config.hpp"
#include "pls4d/kitti/sequence.hpp"
#include "pls4d/metrics/evaluator.hpp"
#include "pls4d/metrics/report.hpp"
#include "pls4d/render/bar_chart.hpp"
#include "pls4d/render/png.hpp"

namespace pls4d::cli {
namespace {

namespace fs = std::filesystem;

struct EvalArgs {
  std::string dataset, predictions, sequences, split, data_cfg, metrics_cfg, metrics = "lstq,pq,mots", format = "text",
                                                                             output, plot;
  int min_inst_points = -1;
  double progress_every = 2.0;  // seconds between progress lines
};

// Every frame of the sequence needs its prediction file and no file may be left over; checked
// before scoring so a bad submission fails in seconds, naming the first offending file.
void checkPredictionFiles(const fs::path& pred_root, const kitti::Sequence& s) {
  const fs::path dir = pred_root / "sequences" / s.id() / "predictions";
  if (!fs::is_directory(dir)) {
    throw Error(ErrorCode::kIo, dir.string(),
                "predictions folder not found (expected " + std::to_string(s.size()) + " files NNNNNN.label)");
  }
  std::size_t found = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() != ".label") continue;
    ++found;
    const std::string stem = e.path().stem().string();
    const bool numbered = stem.size() == 6 && stem.find_first_not_of("0123456789") == std::string::npos;
    if (!numbered || std::stoul(stem) >= s.size()) {
      throw Error(ErrorCode::kMismatch, e.path().string(),
                  "prediction for no frame of sequence " + s.id() + " (" + std::to_string(s.size()) + " frames)");
    }
  }
  if (found == s.size()) return;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const fs::path p = kitti::predictionPath(pred_root, s.id(), static_cast<FrameIndex>(i));
    if (!fs::exists(p)) {
      throw Error(ErrorCode::kMismatch, p.string(),
                  "missing prediction file: " + std::to_string(found) + " prediction files for " +
                      std::to_string(s.size()) + " frames");
    }
  }
}

void writeReport(const std::string& text, const std::string& output) {
  if (output.empty()) {
    std::cout << text << std::flush;
    return;
  }
  writeFileAtomically(output, text);
}

// --plot: per-class bars of the figures the summary holds, one PNG per group of figures.
void writePlots(const metrics::EvalSummary& s, const fs::path& dir) {
  constexpr double kUndefined = std::numeric_limits<double>::quiet_NaN();
  std::vector<std::string> classes(s.class_names.begin() + 1, s.class_names.end());  // class 0 is ignored
  auto perClass = [&](const std::vector<double>& v, bool things_only) {
    std::vector<double> out;
    for (std::size_t c = 1; c < s.class_names.size(); ++c)
      out.push_back(things_only && !s.thing[c] ? kUndefined : v[c]);
    return out;
  };
  std::vector<std::pair<std::string, std::vector<render::BarSeries>>> charts;  // file stem, series
  std::vector<render::BarSeries> main;
  const auto& iou = s.panoptic ? s.panoptic->iou_per_class : s.lstq->iou_per_class;  // --plot needs one of them
  main.push_back({"IoU", perClass(iou, false)});
  if (s.lstq) main.push_back({"S_assoc", perClass(s.lstq->assoc_per_class, true)});
  if (s.panoptic) main.push_back({"PQ", perClass(s.panoptic->pq_per_class, false)});
  charts.emplace_back("per_class", std::move(main));
  if (s.panoptic) {
    charts.emplace_back("panoptic_per_class",
                        std::vector<render::BarSeries>{{"PQ", perClass(s.panoptic->pq_per_class, false)},
                                                       {"SQ", perClass(s.panoptic->sq_per_class, false)},
                                                       {"RQ", perClass(s.panoptic->rq_per_class, false)}});
  }
  for (const auto& [stem, series] : charts) {
    std::string title = "per class:";
    for (const auto& se : series) title += (&se == &series.front() ? " " : ", ") + se.name;
    title += " (" + std::to_string(s.frames) + " frames; no bar: undefined)";
    const fs::path file = dir / (stem + ".png");
    render::writePng(file, render::renderBarChart(classes, series, {title}).image);
    spdlog::info("eval: wrote {}", file.string());
  }
}

int runEval(const EvalArgs& a) {
  const LabelConfig labels = a.data_cfg.empty() ? LabelConfig::loadDefault() : LabelConfig::load(a.data_cfg);
  metrics::MetricsOptions options =
      a.metrics_cfg.empty() ? metrics::loadDefaultMetricsOptions() : metrics::loadMetricsOptions(a.metrics_cfg);
  if (a.min_inst_points >= 0) options.min_inst_points = static_cast<std::uint32_t>(a.min_inst_points);
  const auto metric_set = metrics::MetricSet::parse(a.metrics);
  if (!a.plot.empty() && !metric_set.lstq && !metric_set.panoptic) {
    throw Error(ErrorCode::kInvalidArgument, "--plot",
                "per-class figures (IoU, S_assoc, PQ) need lstq or pq in --metrics (got '" + a.metrics + "')");
  }
  if (!a.plot.empty() && fs::exists(a.plot) && !fs::is_directory(a.plot)) {
    throw Error(ErrorCode::kIo, a.plot, "--plot needs a folder, this is a file");
  }
  metrics::Evaluator ev(labels, options, metric_set);

  const kitti::Dataset dataset(a.dataset);
  const auto seqs = a.sequences.empty() ? labels.split(a.split.empty() ? "valid" : a.split) : parseSequences(a.sequences);
  std::vector<kitti::Sequence> opened;
  std::size_t total = 0;
  for (const auto& id : seqs) {
    opened.push_back(dataset.sequence(id));
    const auto& s = opened.back();
    if (!s.hasLabels()) throw Error(ErrorCode::kIo, (s.dir() / "labels").string(), "ground-truth labels folder missing");
    checkPredictionFiles(a.predictions, s);
    total += s.size();
  }
  spdlog::info("eval: {} sequences, {} frames", opened.size(), total);
  const auto start = std::chrono::steady_clock::now();
  // Sequences are independent: two contiguous groups of them are scored in two threads, each by
  // its own evaluator, merged in sequence order (Evaluator::merge equals one evaluator that saw
  // the frames in that order, up to the last digit of floating-point sums). Two on every machine,
  // not one per core, so that a report is the same to the last digit wherever it is made.
  const std::size_t groups = std::min<std::size_t>(2, opened.size());
  std::vector<std::size_t> first(groups + 1, opened.size());  // group g: opened[first[g], first[g + 1])
  first[0] = 0;
  {
    std::size_t frames = 0, g = 1;
    for (std::size_t k = 0; k < opened.size() && g < groups; ++k) {
      frames += opened[k].size();
      if (frames * groups >= total * g) first[g++] = k + 1;
    }
  }
  std::vector<metrics::Evaluator> evaluators(groups, ev);
  std::vector<std::exception_ptr> failures(groups);
  std::mutex progress;  // guards done and last_report
  std::size_t done = 0;
  auto last_report = start;
  auto score = [&](std::size_t g) {
    try {
      for (std::size_t k = first[g]; k < first[g + 1]; ++k) {
        const auto& s = opened[k];
        for (std::size_t i = 0; i < s.size(); ++i) {
          const auto gt = s.labels(i);
          const auto pred = kitti::readPrediction(a.predictions, s.id(), static_cast<FrameIndex>(i), gt.size());
          evaluators[g].addFrame(s.id(), gt, pred, s.labelPath(i).string(),
                                 kitti::predictionPath(a.predictions, s.id(), static_cast<FrameIndex>(i)).string());
          const std::lock_guard<std::mutex> lock(progress);
          ++done;
          const auto now = std::chrono::steady_clock::now();
          if (std::chrono::duration<double>(now - last_report).count() >= a.progress_every && done < total) {
            const double rate = static_cast<double>(done) / std::chrono::duration<double>(now - start).count();
            spdlog::info("eval: {}/{} frames (sequence {}), {:.1f} frames/s, about {:.0f} s left", done, total, s.id(),
                         rate, static_cast<double>(total - done) / rate);
            last_report = now;
          }
        }
      }
    } catch (...) {
      failures[g] = std::current_exception();
    }
  };
  std::vector<std::thread> workers;
  for (std::size_t g = 1; g < groups; ++g) workers.emplace_back(score, g);
  score(0);
  for (auto& w : workers) w.join();
  for (const auto& f : failures)
    if (f) std::rethrow_exception(f);  // the first group's error first: the first bad file in order
  ev = std::move(evaluators[0]);
  for (std::size_t g = 1; g < groups; ++g) ev.merge(evaluators[g]);
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  spdlog::info("eval: {} frames scored in {:.2f} s on {} thread(s)", done, elapsed, groups);
  const auto summary = ev.summary();
  std::string text;
  if (a.format == "json") text = metrics::toJson(summary).dump(2) + "\n";
  else if (a.format == "markdown") text = metrics::formatMarkdown(summary);
  else text = metrics::formatText(summary);
  writeReport(text, a.output);
  if (!a.plot.empty()) writePlots(summary, a.plot);
  return 0;
}

}  // namespace

Command addEvalCommand(CLI::App& parent) {
  auto args = std::make_shared<EvalArgs>();
  CLI::App* app = parent.add_subcommand("eval", "score predictions: LSTQ, single-scan PQ, MOTSA/PTQ");
  app->footer(
      "Reads ground truth DATASET/sequences/NN/labels/NNNNNN.label and predictions\n"
      "PREDICTIONS/sequences/NN/predictions/NNNNNN.label (uint32 per point: semantic id | instance id << 16,\n"
      "one file per frame). Logs go to stderr, the report to stdout or --output.\n"
      "Exit status: 0 scored, 2 bad input (the message names the file or option), other non-zero: usage error.\n"
      "Example: pls4d eval --dataset /data/kitti --predictions out --sequences 08 --format json --output m.json\n");
  app->add_option("--dataset", args->dataset, "SemanticKITTI root (ROOT/sequences/NN/labels)")->required();
  app->add_option("--predictions", args->predictions, "root of ROOT/sequences/NN/predictions/*.label")->required();
  auto* seq = app->add_option("--sequences", args->sequences, "comma-separated sequences, e.g. 08,09 (8 = 08)");
  app->add_option("--split", args->split, "split of the data config (train, valid, test); default valid")
      ->excludes(seq);
  app->add_option("--data-cfg", args->data_cfg, "label config (default config/semantic-kitti.yaml)");
  app->add_option("--config", args->metrics_cfg, "metrics options (default config/metrics.yaml)");
  app->add_option("--min-inst-points", args->min_inst_points,
                  "LSTQ: ground-truth segments need more points (default lstq.min_inst_points of --config)")
      ->check(CLI::NonNegativeNumber);
  app->add_option("--metrics", args->metrics, "comma-separated subset of lstq,pq,mots")
      ->capture_default_str();
  app->add_option("--format", args->format, "text, json or markdown")
      ->capture_default_str()
      ->check(CLI::IsMember({"text", "json", "markdown"}));
  app->add_option("--output", args->output, "write the report here instead of stdout");
  app->add_option("--plot", args->plot,
                  "also draw per-class bars as PNG: PLOT/per_class.png (IoU, S_assoc, PQ) and, with pq,\n"
                  "PLOT/panoptic_per_class.png (PQ, SQ, RQ)");
  app->add_option("--progress-every", args->progress_every, "seconds between progress lines on stderr")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  return Command{app, [args] {
                   // The report may go to stdout, so every log line (main's error line too) goes to stderr.
                   spdlog::set_default_logger(spdlog::stderr_color_mt("pls4d-eval"));
                   try {
                     return runEval(*args);
                   } catch (const Error&) {
                     throw;
                   } catch (const std::exception& e) {
                     // Filesystem, allocation or library errors: reported like bad input, never a crash.
                     throw Error(ErrorCode::kIo, "pls4d eval", e.what());
                   }
                 }};
}

}  // namespace pls4d::cli
