#include "ingest_options.hpp"

#include <fstream>
#include <set>

#include <yaml-cpp/yaml.h>

#include "pls4d/core/error.hpp"

namespace pls4d::scan_ingest {

IngestOptions loadIngestOptions(const std::string& path) {
  if (!std::ifstream(path)) throw Error(ErrorCode::kIo, path, "cannot open");
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw Error(ErrorCode::kConfig, path, std::string("invalid YAML: ") + e.what());
  }
  const YAML::Node node = root["scan_ingest"];
  if (!node || !node.IsMap()) throw Error(ErrorCode::kConfig, path + ": scan_ingest", "missing or not a map");
  const std::set<std::string> known = {"rate_hz", "wait_for_readers_s", "publish_ground_truth", "ground_truth_readers"};
  for (const auto& kv : node)
    if (known.count(kv.first.as<std::string>()) == 0)
      throw Error(ErrorCode::kConfig, path + ": scan_ingest." + kv.first.as<std::string>(), "unknown key");
  IngestOptions o;
  try {
    if (node["rate_hz"]) o.rate_hz = node["rate_hz"].as<double>();
    if (node["wait_for_readers_s"]) o.wait_for_readers_s = node["wait_for_readers_s"].as<double>();
    if (node["publish_ground_truth"]) o.publish_ground_truth = node["publish_ground_truth"].as<bool>();
    if (node["ground_truth_readers"]) o.ground_truth_readers = node["ground_truth_readers"].as<int>();
  } catch (const YAML::Exception& e) {
    throw Error(ErrorCode::kConfig, path + ": scan_ingest", std::string("bad value: ") + e.what());
  }
  if (!(o.rate_hz >= 0.0)) throw Error(ErrorCode::kConfig, path + ": scan_ingest.rate_hz", "must be >= 0");
  if (!(o.wait_for_readers_s >= 0.0))
    throw Error(ErrorCode::kConfig, path + ": scan_ingest.wait_for_readers_s", "must be >= 0");
  if (o.ground_truth_readers < 0)
    throw Error(ErrorCode::kConfig, path + ": scan_ingest.ground_truth_readers", "must be >= 0");
  return o;
}

}  // namespace pls4d::scan_ingest
