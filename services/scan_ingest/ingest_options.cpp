#include "ingest_options.hpp"

#include "pls4d/core/yaml_section.hpp"

namespace pls4d::scan_ingest {

IngestOptions loadIngestOptions(const std::string& path) {
  yaml::YamlSection top = yaml::YamlSection::topLevel(yaml::loadYamlFile(path, "scan_ingest configuration"), path);
  yaml::YamlSection s = top.section("scan_ingest");
  top.rejectUnknown();
  const IngestOptions defaults;  // every key is optional
  IngestOptions o;
  o.rate_hz = s.get<double>("rate_hz", defaults.rate_hz);
  s.inRange("rate_hz", o.rate_hz, 0.0, 1000.0);
  o.wait_for_readers_s = s.get<double>("wait_for_readers_s", defaults.wait_for_readers_s);
  s.inRange("wait_for_readers_s", o.wait_for_readers_s, 0.0, 3600.0);
  o.publish_ground_truth = s.get<bool>("publish_ground_truth", defaults.publish_ground_truth);
  o.ground_truth_readers = s.get<int>("ground_truth_readers", defaults.ground_truth_readers);
  s.inRange("ground_truth_readers", o.ground_truth_readers, 0, 64);
  o.max_in_flight = s.get<int>("max_in_flight", defaults.max_in_flight);
  s.inRange("max_in_flight", o.max_in_flight, 0, 1000);
  o.max_in_flight_wait_ms = s.get<int>("max_in_flight_wait_ms", defaults.max_in_flight_wait_ms);
  s.inRange("max_in_flight_wait_ms", o.max_in_flight_wait_ms, 0, 3'600'000);
  s.rejectUnknown();
  return o;
}

}  // namespace pls4d::scan_ingest
