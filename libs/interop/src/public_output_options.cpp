#include "pls4d/interop/public_output_options.hpp"

#include "pls4d/core/error.hpp"
#include "pls4d/core/yaml_section.hpp"

namespace pls4d::interop {

PublicOutputOptions loadPublicOutputOptions(const std::string& path) {
  auto top = yaml::YamlSection::topLevel(yaml::loadYamlFile(path, "public output configuration"), path);
  auto s = top.section("public_output");
  PublicOutputOptions o;
  o.enabled = s.get<bool>("enabled");
  o.frame_id = s.get<std::string>("frame_id");
  if (o.frame_id.empty()) throw Error(ErrorCode::kConfig, s.where("frame_id"), "must not be empty");
  o.join_buffer_frames = s.get<int>("join_buffer_frames");
  s.inRange("join_buffer_frames", o.join_buffer_frames, 1, 10000);
  o.velocity_max_gap_frames = s.get<int>("velocity_max_gap_frames");
  s.inRange("velocity_max_gap_frames", o.velocity_max_gap_frames, 1, 1000);
  o.scan_period_s = s.get<double>("scan_period_s");
  s.inRange("scan_period_s", o.scan_period_s, 1e-3, 10.0);
  s.rejectUnknown();
  top.rejectUnknown();
  return o;
}

}  // namespace pls4d::interop
