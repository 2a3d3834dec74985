#include "pls4d/service/stage_service_options.hpp"

#include "pls4d/core/error.hpp"
#include "pls4d/core/yaml_section.hpp"

namespace pls4d::service {

StageServiceOptions loadStageServiceOptions(const std::string& path) {
  const YAML::Node root = yaml::loadYamlFile(path, "stage service options");
  yaml::YamlSection s(root["stage_services"], path + ": stage_services");
  StageServiceOptions o;
  o.wait_for_readers_s = s.get<double>("wait_for_readers_s");
  s.inRange("wait_for_readers_s", o.wait_for_readers_s, 0.0, 3600.0);
  o.frame_gap_timeout_ms = s.get<int>("frame_gap_timeout_ms", o.frame_gap_timeout_ms);  // optional
  s.inRange("frame_gap_timeout_ms", o.frame_gap_timeout_ms, 0, 3'600'000);
  yaml::YamlSection sampler = s.section("volume_sampler");
  o.feedback_timeout_ms = sampler.get<int>("feedback_timeout_ms");
  sampler.inRange("feedback_timeout_ms", o.feedback_timeout_ms, 0, 3'600'000);
  // Optional (configs older than it keep working); below feedback_timeout_ms it acts as that.
  o.feedback_stall_timeout_ms = sampler.get<int>("feedback_stall_timeout_ms", o.feedback_stall_timeout_ms);
  sampler.inRange("feedback_stall_timeout_ms", o.feedback_stall_timeout_ms, 0, 3'600'000);
  o.max_backlog = sampler.get<int>("max_backlog", o.max_backlog);  // optional, like the one above
  sampler.inRange("max_backlog", o.max_backlog, 0, 1000);
  sampler.rejectUnknown();
  yaml::YamlSection inference = s.section("inference");
  o.ground_truth_timeout_ms = inference.get<int>("ground_truth_timeout_ms");
  inference.inRange("ground_truth_timeout_ms", o.ground_truth_timeout_ms, 0, 3'600'000);
  o.inference_release_heap = inference.get<bool>("release_heap", o.inference_release_heap);  // optional
  o.inference_threads = inference.get<int>("threads", o.inference_threads);  // optional: pipeline.yaml's
  inference.inRange("threads", o.inference_threads, 0, 256);
  inference.rejectUnknown();
  yaml::YamlSection sink = s.section("metrics_sink");
  o.lost_frame_timeout_ms = sink.get<int>("lost_frame_timeout_ms");
  sink.inRange("lost_frame_timeout_ms", o.lost_frame_timeout_ms, 1, 3'600'000);
  sink.rejectUnknown();
  s.rejectUnknown();
  return o;
}

}  // namespace pls4d::service
