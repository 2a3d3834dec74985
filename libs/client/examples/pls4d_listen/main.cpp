// pls4d_listen: prints what pls4d publishes on rt/pls4d/labelled_points, one block per scan:
// points per SemanticKITTI class and how many instances each thing class has; optionally saves
// every scan as a binary PCD file. An example of the pls4d_client library: copy this folder,
// then `cmake -S . -B build -DCMAKE_PREFIX_PATH=<where pls4d_client is installed>`.
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <map>
#include <set>
#include <string>

#include <pcl/io/pcd_io.h>
#include <pls4d_client/listener.hpp>

namespace {

// SemanticKITTI's raw class ids (config/semantic-kitti.yaml, "labels").
const std::map<std::uint32_t, const char*> kClassNames = {
    {0, "unlabeled"},        {1, "outlier"},           {10, "car"},          {11, "bicycle"},
    {13, "bus"},             {15, "motorcycle"},       {16, "on-rails"},     {18, "truck"},
    {20, "other-vehicle"},   {30, "person"},           {31, "bicyclist"},    {32, "motorcyclist"},
    {40, "road"},            {44, "parking"},          {48, "sidewalk"},     {49, "other-ground"},
    {50, "building"},        {51, "fence"},            {52, "other-structure"}, {60, "lane-marking"},
    {70, "vegetation"},      {71, "trunk"},            {72, "terrain"},      {80, "pole"},
    {81, "traffic-sign"},    {99, "other-object"},     {252, "moving-car"},  {253, "moving-bicyclist"},
    {254, "moving-person"},  {255, "moving-motorcyclist"}, {256, "moving-on-rails"}, {257, "moving-bus"},
    {258, "moving-truck"},   {259, "moving-other-vehicle"},
};

std::string className(std::uint32_t id) {
  const auto it = kClassNames.find(id);
  return it != kClassNames.end() ? it->second : "class-" + std::to_string(id);
}

const char* const kUsage =
    "usage: pls4d_listen [--count N] [--timeout S] [--pcd-dir DIR] [--domain D] [--topic T] [--reliable]\n"
    "Prints each labelled scan pls4d publishes: points per SemanticKITTI class, instances per class.\n"
    "  --count N     stop after N scans (default: run until Ctrl-C)\n"
    "  --timeout S   give up when no scan arrives for S seconds (default 0: wait forever); exit 1\n"
    "  --pcd-dir DIR also save every scan as DIR/NNNNNN.pcd (binary PointXYZRGBL: x y z rgba label)\n"
    "  --domain D    DDS domain (default: $ROS_DOMAIN_ID, else 0)\n"
    "  --topic T     DDS topic (default rt/pls4d/labelled_points)\n"
    "  --reliable    reliable reader (default: best effort, keep last 5, as ROS 2 sensor data)\n"
    "DDS settings come from CYCLONEDDS_URI as set in the environment.\n";

volatile std::sig_atomic_t g_stop = 0;

void printScan(std::size_t n, const pls4d_client::LabelledScan& scan) {
  std::map<std::uint32_t, std::size_t> points;                   // class -> points
  std::map<std::uint32_t, std::set<std::uint32_t>> instances;    // class -> instance ids
  for (const auto& p : scan.cloud.points) {
    const auto cls = pls4d_client::semanticOf(p.label);
    ++points[cls];
    if (const auto inst = pls4d_client::instanceOf(p.label); inst != 0) instances[cls].insert(inst);
  }
  std::size_t total_instances = 0;
  for (const auto& [cls, ids] : instances) total_instances += ids.size();
  std::printf("scan %zu: stamp %d.%09u, frame %s, %zu points, %zu instances\n", n, scan.sec, scan.nanosec,
              scan.frame_id.c_str(), scan.cloud.size(), total_instances);
  for (const auto& [cls, count] : points) {
    const auto it = instances.find(cls);
    if (it != instances.end())
      std::printf("  %u %s: %zu points, %zu instances\n", cls, className(cls).c_str(), count, it->second.size());
    else
      std::printf("  %u %s: %zu points\n", cls, className(cls).c_str(), count);
  }
  std::fflush(stdout);
}

bool parseNumber(const char* s, double& out) {
  char* end = nullptr;
  out = std::strtod(s, &end);
  return end != s && *end == '\0' && out >= 0;
}

}  // namespace

int main(int argc, char** argv) {
  pls4d_client::ListenerOptions options;
  double count = 0, timeout_s = 0;
  std::string pcd_dir;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const bool has_value = i + 1 < argc;
    double number = 0;
    if (arg == "--help" || arg == "-h") {
      std::fputs(kUsage, stdout);
      return 0;
    } else if (arg == "--reliable") {
      options.reliability = pls4d_client::Reliability::kReliable;
    } else if (has_value && arg == "--count" && parseNumber(argv[i + 1], count)) {
      ++i;
    } else if (has_value && arg == "--timeout" && parseNumber(argv[i + 1], timeout_s)) {
      ++i;
    } else if (has_value && arg == "--domain" && parseNumber(argv[i + 1], number) && number <= 232) {
      options.domain = static_cast<std::uint32_t>(number);
      ++i;
    } else if (has_value && arg == "--topic") {
      options.topic = argv[++i];
    } else if (has_value && arg == "--pcd-dir") {
      pcd_dir = argv[++i];
    } else {
      std::fprintf(stderr, "pls4d_listen: bad argument '%s'%s\n%s", arg.c_str(), has_value ? "" : " (or its value)",
                   kUsage);
      return 2;
    }
  }
  std::signal(SIGINT, [](int) { g_stop = 1; });
  std::signal(SIGTERM, [](int) { g_stop = 1; });
  options.on_rejected = [](const std::string& message) {
    std::fprintf(stderr, "pls4d_listen: skipped a sample: %s\n", message.c_str());
  };
  try {
    pls4d_client::Listener listener(options);
    std::fprintf(stderr, "pls4d_listen: listening on %s, domain %u\n", listener.topic().c_str(), listener.domain());
    const auto slice = std::chrono::milliseconds(200);  // how often Ctrl-C is noticed
    std::size_t received = 0;
    auto last_scan = std::chrono::steady_clock::now();
    while (!g_stop && (count == 0 || received < count)) {
      auto scan = listener.next(slice);
      if (!scan) {
        const std::chrono::duration<double> waited = std::chrono::steady_clock::now() - last_scan;
        if (timeout_s > 0 && waited.count() >= timeout_s) {
          std::fprintf(stderr, "pls4d_listen: no scan for %g s on %s (domain %u, %d publishers matched)\n", timeout_s,
                       listener.topic().c_str(), listener.domain(), listener.matchedPublishers());
          return 1;
        }
        continue;
      }
      last_scan = std::chrono::steady_clock::now();
      printScan(++received, *scan);
      if (!pcd_dir.empty()) {
        char name[32];
        std::snprintf(name, sizeof name, "/%06zu.pcd", received - 1);
        if (pcl::io::savePCDFileBinary(pcd_dir + name, scan->cloud) != 0) {
          std::fprintf(stderr, "pls4d_listen: cannot write %s%s\n", pcd_dir.c_str(), name);
          return 2;
        }
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pls4d_listen: %s\n", e.what());
    return 2;
  }
  return 0;
}
