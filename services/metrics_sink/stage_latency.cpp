#include "stage_latency.hpp"

#include <cstdio>

namespace pls4d::metrics_sink {

void StageLatency::add(const transport::Header& header, std::int64_t received_ns) {
  for (const auto& s : header.trace) {
    if (!processing_ms_.count(s.stage)) order_.push_back(s.stage);
    processing_ms_[s.stage].add(static_cast<double>(s.published_ns - s.received_ns) * 1e-6);
    latency_ms_[s.stage].add(static_cast<double>(s.published_ns - header.sensor_stamp_ns) * 1e-6);
  }
  if (end_to_end_ms_.count() == 0) first_ns_ = received_ns;
  last_ns_ = received_ns;
  end_to_end_ms_.add(static_cast<double>(received_ns - header.sensor_stamp_ns) * 1e-6);
}

std::string StageLatency::formatTrace(const transport::Header& header, std::int64_t received_ns) {
  const auto ms = [&](std::int64_t ns) { return static_cast<double>(ns - header.sensor_stamp_ns) * 1e-6; };
  std::string out;
  char part[96];
  for (const auto& s : header.trace) {
    std::snprintf(part, sizeof part, "%s %.1f-%.1f, ", s.stage.c_str(), ms(s.received_ns), ms(s.published_ns));
    out += part;
  }
  std::snprintf(part, sizeof part, "sink %.1f ms", ms(received_ns));
  return out + part;
}

nlohmann::json StageLatency::toJson() const {
  nlohmann::json stages = nlohmann::json::array();
  for (const auto& name : order_) {
    const auto& p = processing_ms_.at(name);
    const auto& l = latency_ms_.at(name);
    stages.push_back({{"stage", name},
                      {"processing_ms_p50", p.percentile(50)},
                      {"processing_ms_p99", p.percentile(99)},
                      {"latency_ms_p50", l.percentile(50)},
                      {"latency_ms_p99", l.percentile(99)}});
  }
  return {{"frames", frames()},
          {"stages", stages},
          {"end_to_end_ms_p50", end_to_end_ms_.percentile(50)},
          {"end_to_end_ms_p99", end_to_end_ms_.percentile(99)},
          {"feedback_late", late_},
          {"skipped", skipped_.size()},
          {"skipped_frames", skipped_},
          // Scans per second between the first and the last arrival.
          {"throughput_scans_per_s",
           frames() > 1 ? static_cast<double>(frames() - 1) / (static_cast<double>(last_ns_ - first_ns_) * 1e-9) : 0.0}};
}

std::string StageLatency::formatTable() const {
  std::string out = "stage                 processing p50/p99 ms   latency p50/p99 ms\n";
  char line[160];
  for (const auto& name : order_) {
    const auto& p = processing_ms_.at(name);
    const auto& l = latency_ms_.at(name);
    std::snprintf(line, sizeof line, "%-20s %10.1f %8.1f %12.1f %8.1f\n", name.c_str(), p.percentile(50),
                  p.percentile(99), l.percentile(50), l.percentile(99));
    out += line;
  }
  std::snprintf(line, sizeof line, "%-20s %19s %12.1f %8.1f\nframes %zu, feedback late %zu, skipped %zu\n",
                "end to end (sink)", "", end_to_end_ms_.percentile(50), end_to_end_ms_.percentile(99), frames(), late_,
                skipped_.size());
  return out + line;
}

}  // namespace pls4d::metrics_sink
