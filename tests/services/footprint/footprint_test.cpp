// Only the binaries that run the network load LibTorch (about 0.7 s and 165 MB just to start):
// every other service binary, the pls4d CLI (synth, eval) and every test executable outside
// tests/model must start without it, and a service answers --help within a small footprint.
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "pls4d/testing/test_paths.hpp"

extern char** environ;

namespace fs = std::filesystem;

namespace pls4d {
namespace {

struct Finished {
  int exit_code = -1;
  std::string output;  // stdout and stderr
  double wall_ms = 0.0;
  long max_rss_kb = 0;
};

// Runs `argv` to completion with `extra_env` added to this process's environment.
Finished runProcess(const std::vector<std::string>& args, const std::vector<std::string>& extra_env = {}) {
  std::vector<std::string> env_strings(extra_env);
  for (char** e = environ; *e != nullptr; ++e) env_strings.emplace_back(*e);
  std::vector<char*> envp, argv;
  for (auto& e : env_strings) envp.push_back(e.data());
  envp.push_back(nullptr);
  std::vector<std::string> arg_strings(args);
  for (auto& a : arg_strings) argv.push_back(a.data());
  argv.push_back(nullptr);

  int out[2];
  Finished f;
  if (pipe(out) != 0) return f;
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, out[1], 1);
  posix_spawn_file_actions_adddup2(&actions, out[1], 2);
  posix_spawn_file_actions_addclose(&actions, out[0]);
  const auto t0 = std::chrono::steady_clock::now();
  pid_t pid = -1;
  const int spawned = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), envp.data());
  posix_spawn_file_actions_destroy(&actions);
  close(out[1]);
  if (spawned != 0) {
    close(out[0]);
    return f;
  }
  char buf[4096];
  for (ssize_t n; (n = read(out[0], buf, sizeof buf)) > 0;) f.output.append(buf, static_cast<std::size_t>(n));
  close(out[0]);
  int status = 0;
  rusage usage{};
  wait4(pid, &status, 0, &usage);
  f.wall_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  f.max_rss_kb = usage.ru_maxrss;
  f.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return f;
}

// The shared libraries the dynamic loader would map for `binary` (what ldd prints).
std::string loadedLibraries(const fs::path& binary) {
  return runProcess({binary.string()}, {"LD_TRACE_LOADED_OBJECTS=1"}).output;
}

bool loadsTorch(const fs::path& binary) {
  const std::string libs = loadedLibraries(binary);
  return libs.find("libtorch") != std::string::npos || libs.find("libc10") != std::string::npos;
}

fs::path serviceBinary(const std::string& folder, const std::string& name) {
  return testing::binaryDir() / "services" / folder / name;
}

const std::vector<std::pair<std::string, std::string>> kTorchFree = {
    {"pls4d", "pls4d"},           {"scan_ingest", "scan_ingest"}, {"ego_align", "ego_align"},
    {"volume_sampler", "volume_sampler"}, {"tracker", "tracker"}, {"metrics_sink", "metrics_sink"},
    {"public_output", "public_output"},
};

TEST(FootprintTest, TheDetectionSeesTorchInTheNetworkBinaries) {
  // Without this the test below could pass by never finding anything.
  EXPECT_TRUE(loadsTorch(serviceBinary("inference", "inference")));
  EXPECT_TRUE(loadsTorch(serviceBinary("pls4d", "pls4d-network")));
}

TEST(FootprintTest, BinariesThatDoNotRunTheNetworkNeverLoadTorch) {
  for (const auto& [folder, name] : kTorchFree) {
    const auto bin = serviceBinary(folder, name);
    ASSERT_TRUE(fs::exists(bin)) << bin;
    EXPECT_FALSE(loadsTorch(bin)) << name << " loads LibTorch:\n" << loadedLibraries(bin);
  }
}

// --help of a torch-free binary: 4-11 ms and 5-8 MB here (scripts/bench_startup); the bounds
// leave room for a loaded CI machine, and the 0.8 s and 160 MB of a LibTorch start are far
// above them. The peak RSS a spawned child reports includes this test process's own pages
// (they are the child's until exec), so it is an upper bound.
#if defined(__SANITIZE_ADDRESS__)
// scripts/test --sanitize: ASan's allocator and shadow pages make a torch-free --help about
// 100 MB and 0.25 s, a LibTorch one 500 MB and 3.3 s; the bounds stay between the two.
constexpr long kHelpRssKb = 200 * 1024;
constexpr double kHelpWallMs = 1500.0;
#else
constexpr long kHelpRssKb = 30 * 1024;
constexpr double kHelpWallMs = 300.0;
#endif

TEST(FootprintTest, HelpIsQuickAndSmallWithoutTorch) {
  for (const auto& [folder, name] : kTorchFree) {
    const auto f = runProcess({serviceBinary(folder, name).string(), "--help"});
    EXPECT_EQ(f.exit_code, 0) << name << ":\n" << f.output;
    EXPECT_LT(f.max_rss_kb, kHelpRssKb) << name;
    EXPECT_LT(f.wall_ms, kHelpWallMs) << name;
    std::printf("%-15s --help: %6.1f ms, peak RSS %5.1f MB\n", name.c_str(), f.wall_ms, f.max_rss_kb / 1024.0);
  }
}

TEST(FootprintTest, TestExecutablesOutsideTheModelTestsNeverLoadTorch) {
  const fs::path tests = testing::binaryDir() / "tests";
  std::size_t checked = 0;
  for (const auto& entry : fs::recursive_directory_iterator(tests)) {
    const auto& p = entry.path();
    if (!entry.is_regular_file() || p.filename().string().find("_test") == std::string::npos) continue;
    if (p.extension() != "" || access(p.c_str(), X_OK) != 0) continue;
    if (fs::relative(p, tests).begin()->string() == "model") continue;  // the network's own tests
    EXPECT_FALSE(loadsTorch(p)) << fs::relative(p, tests) << " loads LibTorch";
    ++checked;
  }
  EXPECT_GE(checked, 20u);
}

}  // namespace
}  // namespace pls4d
