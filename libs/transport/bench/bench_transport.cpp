// bench_transport: latency and throughput of 2 MB scans between two processes on loopback,
// through pls4d::transport with the shipped config (config/cyclonedds.xml, or CYCLONEDDS_URI) and
// a QoS profile (default: lossless from config/qos.yaml; --qos, --profile to compare others).
// The process forks: the child subscribes, the parent publishes. Phase 1 publishes at a fixed
// rate (the LiDAR's 10 Hz) and measures stamp-to-received latency (conversion into the C++
// message included); phase 2 publishes a burst as fast as backpressure lets it: throughput.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include "pls4d/transport/environment.hpp"
#include "pls4d/transport/messages.hpp"
#include "pls4d/transport/participant.hpp"
#include "pls4d/transport/qos.hpp"
#include "pls4d/transport/reader.hpp"
#include "pls4d/transport/waitset.hpp"
#include "pls4d/transport/writer.hpp"

using namespace pls4d::transport;

namespace {

std::int64_t nowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(p * static_cast<double>(v.size() - 1) + 0.5);
  return v[std::min(i, v.size() - 1)];
}

struct ChildResult {
  std::vector<double> latency_ms;  // phase 1
  double burst_seconds = 0.0;      // phase 2: first to last receipt
  std::uint32_t burst_received = 0;
};

constexpr std::uint32_t kDomain = 23;  // not the pipeline's domain

// Receives rate_frames + burst_frames scans and writes the figures to fd.
int runSubscriber(const std::string& topic_name, const QosProfile& qos, int rate_frames, int burst_frames, int fd) {
  Participant participant(kDomain);
  Topic<RawScan> topic(participant, topic_name);
  Reader<RawScan> reader(topic, qos);
  WaitSet ws(participant);
  ws.attach(reader);
  ChildResult r;
  std::int64_t burst_first = 0, burst_last = 0;
  int received = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (received < rate_frames + burst_frames && std::chrono::steady_clock::now() < deadline) {
    ws.wait(std::chrono::milliseconds(200));
    for (const auto& m : reader.take(4)) {
      const std::int64_t t = nowNs();
      ++received;
      if (m.header.sequence == "rate") {
        r.latency_ms.push_back(static_cast<double>(t - m.header.sensor_stamp_ns) * 1e-6);
      } else {
        if (r.burst_received++ == 0) burst_first = m.header.sensor_stamp_ns;  // send time of the first
        burst_last = t;
      }
    }
  }
  r.burst_seconds = static_cast<double>(burst_last - burst_first) * 1e-9;
  const auto n = static_cast<std::uint32_t>(r.latency_ms.size());
  bool ok = write(fd, &n, sizeof(n)) == sizeof(n);
  ok = ok && write(fd, r.latency_ms.data(), n * sizeof(double)) == static_cast<ssize_t>(n * sizeof(double));
  ok = ok && write(fd, &r.burst_seconds, sizeof(double)) == sizeof(double);
  ok = ok && write(fd, &r.burst_received, sizeof(std::uint32_t)) == sizeof(std::uint32_t);
  return ok ? 0 : 1;
}

template <typename T>
bool readAll(int fd, T* data, std::size_t count) {
  auto* p = reinterpret_cast<char*>(data);
  std::size_t left = count * sizeof(T);
  while (left > 0) {
    const ssize_t got = read(fd, p, left);
    if (got <= 0) return false;
    p += got;
    left -= static_cast<std::size_t>(got);
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"bench_transport: 2 MB scans between two processes over pls4d::transport (loopback)"};
  int points = 131072;  // 16 bytes each: 2 MiB
  double rate_hz = 10.0;
  int rate_frames = 50;
  int burst_frames = 100;
  std::string json_path, qos_file, profile = "lossless";
  app.add_option("--points", points, "points per scan (16 bytes each)")->check(CLI::PositiveNumber);
  app.add_option("--rate", rate_hz, "publish rate of the latency phase, Hz")->check(CLI::PositiveNumber);
  app.add_option("--frames", rate_frames, "scans in the latency phase")->check(CLI::PositiveNumber);
  app.add_option("--burst", burst_frames, "scans in the throughput phase")->check(CLI::PositiveNumber);
  app.add_option("--json", json_path, "also write the figures as JSON to this file");
  app.add_option("--qos", qos_file, "QoS YAML (default: config/qos.yaml)");
  app.add_option("--profile", profile, "QoS profile of that file for both ends")->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  try {
    prepareTransport();
    const auto config = qos_file.empty() ? loadDefaultTransportConfig() : loadTransportConfig(qos_file);
    const QosProfile qos = config.profile(profile);
    const std::string topic_name = "pls4d_bench/raw_scan/" + std::to_string(getpid());
    int fds[2];
    if (pipe(fds) != 0) throw std::runtime_error("pipe failed");
    const pid_t child = fork();
    if (child == 0) {
      close(fds[0]);
      _exit(runSubscriber(topic_name, qos, rate_frames, burst_frames, fds[1]));
    }
    close(fds[1]);

    Participant participant(kDomain);
    Topic<RawScan> topic(participant, topic_name);
    Writer<RawScan> writer(topic, qos);
    if (!writer.waitForReaders(1, std::chrono::seconds(20))) throw std::runtime_error("subscriber not discovered");
    std::this_thread::sleep_for(std::chrono::milliseconds(200));  // let the reader finish matching

    RawScan scan;
    scan.header.sensor_id = "bench";
    std::vector<float> xyzr(static_cast<std::size_t>(points) * 4);
    for (std::size_t i = 0; i < xyzr.size(); ++i) xyzr[i] = static_cast<float>(i % 1000) * 0.01f;
    scan.cloud = pls4d::PointCloud(std::move(xyzr));
    const double bytes = static_cast<double>(scan.cloud.raw().size() * sizeof(float));

    std::vector<double> write_ms;
    scan.header.sequence = "rate";
    const auto period = std::chrono::duration<double>(1.0 / rate_hz);
    auto next = std::chrono::steady_clock::now();
    for (int i = 0; i < rate_frames; ++i) {
      std::this_thread::sleep_until(next);
      next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(period);
      scan.header.frame = static_cast<pls4d::FrameIndex>(i);
      scan.header.sensor_stamp_ns = nowNs();
      const auto t0 = std::chrono::steady_clock::now();
      writer.write(scan);
      write_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    }
    scan.header.sequence = "burst";
    const auto b0 = std::chrono::steady_clock::now();
    for (int i = 0; i < burst_frames; ++i) {
      scan.header.frame = static_cast<pls4d::FrameIndex>(rate_frames + i);
      scan.header.sensor_stamp_ns = nowNs();
      writer.write(scan);
    }
    const double send_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - b0).count();

    std::uint32_t n = 0;
    ChildResult r;
    bool ok = readAll(fds[0], &n, 1);
    r.latency_ms.resize(n);
    ok = ok && readAll(fds[0], r.latency_ms.data(), n) && readAll(fds[0], &r.burst_seconds, 1) &&
         readAll(fds[0], &r.burst_received, 1);
    int status = 0;
    waitpid(child, &status, 0);
    if (!ok || status != 0) throw std::runtime_error("subscriber failed");

    const double mb = bytes / (1024.0 * 1024.0);
    nlohmann::json j = {
        {"scan_bytes", bytes},
        {"qos_profile", profile},
        {"rate_hz", rate_hz},
        {"rate_frames_sent", rate_frames},
        {"rate_frames_received", n},
        {"latency_p50_ms", percentile(r.latency_ms, 0.5)},
        {"latency_p99_ms", percentile(r.latency_ms, 0.99)},
        {"latency_max_ms", percentile(r.latency_ms, 1.0)},
        {"write_call_p50_ms", percentile(write_ms, 0.5)},
        {"burst_frames_sent", burst_frames},
        {"burst_frames_received", r.burst_received},
        {"burst_throughput_MiB_s", r.burst_seconds > 0 ? mb * r.burst_received / r.burst_seconds : 0.0},
        {"burst_scans_per_s", r.burst_seconds > 0 ? r.burst_received / r.burst_seconds : 0.0},
        {"burst_send_seconds", send_seconds},
    };
    std::printf("bench_transport: %.2f MiB scans, 2 processes, loopback, QoS profile %s\n", mb, profile.c_str());
    std::printf("  %-34s %10s\n", "figure", "value");
    std::printf("  %-34s %7u/%-3d\n", "scans received at rate", n, rate_frames);
    std::printf("  %-34s %10.2f\n", "latency p50 (ms)", j["latency_p50_ms"].get<double>());
    std::printf("  %-34s %10.2f\n", "latency p99 (ms)", j["latency_p99_ms"].get<double>());
    std::printf("  %-34s %10.2f\n", "latency max (ms)", j["latency_max_ms"].get<double>());
    std::printf("  %-34s %10.2f\n", "write() call p50 (ms)", j["write_call_p50_ms"].get<double>());
    std::printf("  %-34s %7u/%-3d\n", "burst scans received", r.burst_received, burst_frames);
    std::printf("  %-34s %10.1f\n", "burst throughput (MiB/s)", j["burst_throughput_MiB_s"].get<double>());
    std::printf("  %-34s %10.1f\n", "burst scans per second", j["burst_scans_per_s"].get<double>());
    std::printf("%s\n", j.dump().c_str());
    if (!json_path.empty()) std::ofstream(json_path) << j.dump(2) << "\n";
    return 0;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
}
