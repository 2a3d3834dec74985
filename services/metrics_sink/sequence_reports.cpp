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
  if (!s) {
    s = std::make_unique<State>(State{metrics::SequenceScorer(labels_, options_, id), StageLatency{}});
    order_.push_back(id);
  }
  return *s;
}

void SequenceReports::addTrace(const SequenceId& id, const transport::Header& header, std::int64_t received_ns) {
  state(id).latency.add(header, received_ns);
  stream_.add(header, received_ns);
}

void SequenceReports::countLate(const SequenceId& id) {
  state(id).latency.countLate();
  stream_.countLate();
}

void SequenceReports::countSkipped(const SequenceId& id, FrameIndex frame) {
  state(id).latency.countSkipped(frame);
  stream_.countSkipped(frame);
}

void SequenceReports::countInvalid(const SequenceId& id, std::size_t points) {
  if (points == 0) return;
  State& s = state(id);
  s.invalid_points += points;
  ++s.scans_with_invalid;
}

std::string SequenceReports::write(const SequenceId& id, const std::vector<FrameIndex>& lost, std::size_t tail_lost) {
  State& s = state(id);
  const auto summary = s.scorer.summary();
  nlohmann::json j = {{"sensor", sensor_},
                      {"sequence", id},
                      {"timing", s.latency.toJson()},
                      {"complete", lost.empty() && tail_lost == 0},
                      {"lost_frames", lost},
                      {"lost_after_last", tail_lost},
                      {"invalid_points", {{"points", s.invalid_points}, {"scans", s.scans_with_invalid}}}};
  if (summary.frames > 0) j["metrics"] = metrics::toJson(summary);
  std::string text = (summary.frames > 0 ? metrics::formatText(summary) : std::string()) + s.latency.formatTable();
  if (s.invalid_points > 0) {
    text += "points outside the validity range (dropped, label 0): " + std::to_string(s.invalid_points) + " in " +
            std::to_string(s.scans_with_invalid) + " scan(s)\n";
  }
  if (!lost.empty()) {
    std::string frames;
    for (FrameIndex f : lost) frames += (frames.empty() ? "" : ", ") + std::to_string(f);
    text += "INCOMPLETE: " + std::to_string(lost.size()) + " frame(s) lost, not scored: " + frames + "\n";
  }
  if (tail_lost > 0) text += "INCOMPLETE: " + std::to_string(tail_lost) + " frame(s) after the last one never came\n";
  metrics::writeReportFiles(std::filesystem::path(report_dir_) / ("sequence_" + id), j, text);
  std::string names;
  for (const auto& q : order_) names += (names.empty() ? "" : ", ") + q;
  metrics::writeReportFiles(std::filesystem::path(report_dir_) / "stream",
                            {{"sensor", sensor_}, {"sequences", order_}, {"timing", stream_.toJson()}},
                            "stream of sequence(s) " + names + "\n" + stream_.formatTable());
  return text;
}

}  // namespace pls4d::metrics_sink
