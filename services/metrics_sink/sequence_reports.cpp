#include "sequence_reports.hpp"

#include <filesystem>

#include <nlohmann/json.hpp>

#include "pls4d/metrics/report.hpp"

namespace pls4d::metrics_sink {

SequenceReports::SequenceReports(LabelConfig labels, metrics::MetricsOptions options, std::string sensor,
                                 std::string report_dir)
    : labels_(std::move(labels)),
      options_(std::move(options)),
      sensor_(std::move(sensor)),
      report_dir_(std::move(report_dir)) {}

SequenceReports::State& SequenceReports::state(const SequenceId& id) {
  auto& s = sequences_[id];
  if (!s) s = std::make_unique<State>(State{metrics::SequenceScorer(labels_, options_, id), StageLatency{}});
  return *s;
}

std::string SequenceReports::write(const SequenceId& id) {
  State& s = state(id);
  const auto summary = s.scorer.summary();
  nlohmann::json j = {{"sensor", sensor_}, {"sequence", id}, {"timing", s.latency.toJson()}};
  if (summary.frames > 0) j["metrics"] = metrics::toJson(summary);
  const std::string text = (summary.frames > 0 ? metrics::formatText(summary) : std::string()) + s.latency.formatTable();
  metrics::writeReportFiles(std::filesystem::path(report_dir_) / ("sequence_" + id), j, text);
  return text;
}

}  // namespace pls4d::metrics_sink
