#include "pls4d/tracking/tracking_options.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include "pls4d/core/error.hpp"
#include "pls4d/core/paths.hpp"
#include "pls4d/core/yaml_section.hpp"

namespace pls4d::tracking {

const char* toString(TrackerKind kind) { return kind == TrackerKind::kAssociation ? "association" : "kalman"; }

void validate(const TrackerOptions& o, const std::string& where) {
  auto fail = [&](const std::string& field, const std::string& why) { throw Error(ErrorCode::kConfig, where + "." + field, why); };
  auto positive = [&](double v, const std::string& field) {
    if (!(v > 0.0) || !std::isfinite(v)) fail(field, "must be a positive number");
  };
  if (o.min_output_points < 0) fail("min_output_points", "must be >= 0");
  if (o.first_track_id < 1 || o.first_track_id > 0xFFFF) fail("first_track_id", "must be in 1..65535");
  const auto& a = o.association;
  if (!(a.min_iou >= 0.0 && a.min_iou < 1.0)) fail("association.min_iou", "must be in [0, 1)");
  if (a.min_previous_points < 0) fail("association.min_previous_points", "must be >= 0");
  if (a.min_current_points < 0) fail("association.min_current_points", "must be >= 0");
  if (a.max_age < 0) fail("association.max_age", "must be >= 0");
  if (!(a.centroid_gate_m >= 0.0) || !std::isfinite(a.centroid_gate_m)) fail("association.centroid_gate_m", "must be a number >= 0");
  const auto& k = o.kalman;
  positive(k.gate_m, "kalman.gate_m");
  if (k.min_hits < 1) fail("kalman.min_hits", "must be >= 1");
  if (k.max_age < 0) fail("kalman.max_age", "must be >= 0");
  if (k.min_detection_points < 1) fail("kalman.min_detection_points", "must be >= 1");
  positive(k.process_noise_position, "kalman.process_noise_position");
  positive(k.process_noise_velocity, "kalman.process_noise_velocity");
  positive(k.process_noise_extent, "kalman.process_noise_extent");
  positive(k.measurement_noise_position, "kalman.measurement_noise_position");
  positive(k.measurement_noise_extent, "kalman.measurement_noise_extent");
  positive(k.initial_velocity_variance, "kalman.initial_velocity_variance");
}

TrackerOptions parseTrackerOptions(const std::string& yaml_text, const std::string& source) {
  const YAML::Node root = yaml::parseYaml(yaml_text, source);
  const std::string where = source + ": tracking";
  yaml::YamlSection s(root["tracking"], where);
  TrackerOptions o;
  const auto kind = s.get<std::string>("tracker");
  if (kind == "association") {
    o.tracker = TrackerKind::kAssociation;
  } else if (kind == "kalman") {
    o.tracker = TrackerKind::kKalman;
  } else {
    throw Error(ErrorCode::kConfig, where + ".tracker", "'" + kind + "' is not association or kalman");
  }
  o.min_output_points = s.get<int>("min_output_points");
  o.first_track_id = s.get<int>("first_track_id");
  s.get<YAML::Node>("association");
  s.get<YAML::Node>("kalman");
  s.rejectUnknown();

  yaml::YamlSection a(root["tracking"]["association"], where + ".association");
  o.association.min_iou = a.get<double>("min_iou");
  o.association.min_previous_points = a.get<int>("min_previous_points");
  o.association.min_current_points = a.get<int>("min_current_points");
  o.association.max_age = a.get<int>("max_age");
  o.association.centroid_gate_m = a.get<double>("centroid_gate_m");
  a.rejectUnknown();

  yaml::YamlSection k(root["tracking"]["kalman"], where + ".kalman");
  auto& ko = o.kalman;
  ko.gate_m = k.get<double>("gate_m");
  ko.min_hits = k.get<int>("min_hits");
  ko.max_age = k.get<int>("max_age");
  ko.min_detection_points = k.get<int>("min_detection_points");
  ko.process_noise_position = k.get<double>("process_noise_position");
  ko.process_noise_velocity = k.get<double>("process_noise_velocity");
  ko.process_noise_extent = k.get<double>("process_noise_extent");
  ko.measurement_noise_position = k.get<double>("measurement_noise_position");
  ko.measurement_noise_extent = k.get<double>("measurement_noise_extent");
  ko.initial_velocity_variance = k.get<double>("initial_velocity_variance");
  k.rejectUnknown();

  validate(o, where);
  return o;
}

TrackerOptions loadTrackerOptions(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error(ErrorCode::kIo, path, "cannot open tracking options");
  std::stringstream ss;
  ss << in.rdbuf();
  return parseTrackerOptions(ss.str(), path);
}

TrackerOptions loadDefaultTrackerOptions() { return loadTrackerOptions(configPath("tracking.yaml")); }

}  // namespace pls4d::tracking
