// Every service binary answers --help, and a running one exits with status 0 soon after SIGTERM
// (the launch script and container runtimes stop services that way).
#include <unistd.h>

#include <sys/wait.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "pls4d/core/paths.hpp"
#include "pls4d/testing/test_paths.hpp"

namespace fs = std::filesystem;

namespace pls4d {
namespace {

constexpr int kDomain = 65;  // own domain: no other suite's participants

std::string readFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

int run(const std::string& cmd) {
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

class ServiceLifecycleTest : public ::testing::TestWithParam<const char*> {
 protected:
  // ego_align and scan_ingest need a sequence folder: two synthetic frames.
  void synth() {
    const auto pls4d = testing::binaryDir() / "services" / "pls4d" / "pls4d";
    ASSERT_EQ(run(pls4d.string() + " synth --out " + (tmp_.path() / "data").string() + " --sequences 1 --frames 2 > " +
                  (tmp_.path() / "synth.log").string() + " 2>&1"),
              0)
        << readFile(tmp_.path() / "synth.log");
  }

  std::string binary() const {
    return (testing::binaryDir() / "services" / GetParam() / GetParam()).string();
  }
  // Arguments that start the service for real (it then waits for data).
  std::string arguments() const {
    const std::string name = GetParam();
    const std::string common = " --domain " + std::to_string(kDomain) + " --sensor lifecycle_" +
                               std::to_string(getpid()) + "_" + name;
    const std::string seq = (tmp_.path() / "data" / "sequences" / "00").string();
    if (name == "scan_ingest") return seq + common + " --rate 0";  // waits for its readers
    if (name == "ego_align") return seq + common;
    if (name == "inference") return common + " --backend oracle";
    if (name == "metrics_sink") return common + " --out " + (tmp_.path() / ("out_" + name)).string();
    return common;
  }

  testing::TempDir tmp_{"pls4d-lifecycle"};
};

TEST_P(ServiceLifecycleTest, AnswersHelp) {
  const auto log = tmp_.path() / (std::string(GetParam()) + "_help.log");
  ASSERT_EQ(run(binary() + " --help > " + log.string() + " 2>&1"), 0) << readFile(log);
  EXPECT_NE(readFile(log).find("--domain"), std::string::npos) << readFile(log);
}

TEST_P(ServiceLifecycleTest, ExitsCleanlyOnSigterm) {
  const std::string name = GetParam();
  if (name == "scan_ingest" || name == "ego_align") {
    ASSERT_NO_FATAL_FAILURE(synth());
  }
  const auto log = tmp_.path() / (std::string(GetParam()) + ".log");
  // Start, wait until the service has set up DDS (its first log line after the participant;
  // scan_ingest logs nothing while it waits for readers: 5 s at most), SIGTERM it and report its
  // exit status; a service still running 10 s after SIGTERM is killed (status 124): a failure.
  const std::string script =
      "timeout -s KILL 30 bash -c '" + binary() + " " + arguments() + " > " + log.string() +
      " 2>&1 & pid=$!; for i in $(seq 50); do grep -q \"ready\\|aligning\" " + log.string() +
      " && break; kill -0 $pid 2>/dev/null || break; sleep 0.1; done; sleep 0.3; "
      // Its process name is its own (a re-execution must not turn it into \"exe\").
      "test \"$(cat /proc/$pid/comm)\" = " + name + " || { echo comm $(cat /proc/$pid/comm); kill -KILL $pid; exit 3; }; "
      "kill -TERM $pid; "
      "timeout 10 tail --pid=$pid -f /dev/null || { kill -KILL $pid; exit 124; }; wait $pid'";
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(run(script), 0) << readFile(log);
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(25));
}

// The binaries that run tensors (pls4d, inference) re-execute themselves when OpenBLAS chose weaker
// kernels than the CPU runs, or OMP_WAIT_POLICY is unset (pls4d/model/blas_kernels.hpp). OPENBLAS_VERBOSE=2 makes OpenBLAS
// print "Core: <name>" each time it loads, so the last such line names the kernels in use.
// `pls4d` does it only for the subcommands that run tensors (train, run).
std::vector<std::string> blasCores(const std::string& binary, const std::string& env, const fs::path& log) {
  EXPECT_EQ(run(env + " OPENBLAS_VERBOSE=2 " + binary + " > " + log.string() + " 2>&1"), 0) << readFile(log);
  std::vector<std::string> cores;
  std::istringstream in(readFile(log));
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("Core: ", 0) == 0) cores.push_back(line.substr(6));
  }
  return cores;
}

TEST(TensorProcessTest, RunsTheWidestBlasKernelsTheCpuSupports) {
  __builtin_cpu_init();
  const bool avx512 = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
                      __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx512dq");
  const bool avx2 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  testing::TempDir tmp{"pls4d-blas"};
  const auto bin = testing::binaryDir() / "services";
  for (const auto& binary : {(bin / "pls4d" / "pls4d").string() + " train --help",
                             (bin / "pls4d" / "pls4d").string() + " run --help",
                             (bin / "inference" / "inference").string() + " --help"}) {
    SCOPED_TRACE(binary);
    const auto cores = blasCores(binary, "env -u OPENBLAS_CORETYPE -u PLS4D_RUNTIME_REEXEC", tmp.path() / "help.log");
    if (cores.empty()) GTEST_SKIP() << "the system BLAS is not OpenBLAS (no Core: line)";
    const std::string used = cores.back();
    if (avx512) {
      EXPECT_TRUE(used == "SkylakeX" || used == "Cooperlake" || used == "SapphireRapids") << used;
    } else if (avx2) {
      EXPECT_NE(used, "Prescott");
      EXPECT_NE(used, "Nehalem");
    }
    EXPECT_LE(cores.size(), 2u) << "re-executed more than once";
    // The user's choice wins, and PLS4D_KEEP_BLAS_CORE keeps OpenBLAS's own.
    // (The process may still re-execute once for OMP_WAIT_POLICY, with the same core.)
    for (const auto& core : blasCores(binary, "OPENBLAS_CORETYPE=Prescott", tmp.path() / "forced.log")) {
      EXPECT_EQ(core, "Prescott");
    }
    for (const auto& core : blasCores(binary, "env -u OPENBLAS_CORETYPE PLS4D_KEEP_BLAS_CORE=1", tmp.path() / "kept.log")) {
      EXPECT_EQ(core, cores.front());
    }
  }
}

// OMP_DISPLAY_ENV=verbose makes libgomp print its settings each time it loads. GOMP_SPINCOUNT is
// what its threads do in a barrier: 0 is passive; 300000 spins first, which is libgomp's default
// (it then prints OMP_WAIT_POLICY as 'PASSIVE' all the same, so that line cannot tell).
std::vector<std::string> spinCounts(const std::string& binary, const std::string& env, const fs::path& log) {
  EXPECT_EQ(run(env + " OMP_DISPLAY_ENV=verbose " + binary + " > " + log.string() + " 2>&1"), 0) << readFile(log);
  std::vector<std::string> counts;
  std::istringstream in(readFile(log));
  const std::string key = "GOMP_SPINCOUNT = '";
  for (std::string line; std::getline(in, line);) {
    const auto at = line.find(key);
    if (at == std::string::npos) continue;
    const auto begin = at + key.size();
    counts.push_back(line.substr(begin, line.find('\'', begin) - begin));
  }
  return counts;
}

// Spinning waits made the network 5x slower as soon as anything else wanted a core, so the tensor
// binaries wait passively unless the user chose a policy.
TEST(TensorProcessTest, OpenMpThreadsWaitPassivelyUnlessTheUserChose) {
  testing::TempDir tmp{"pls4d-omp"};
  const auto bin = testing::binaryDir() / "services";
  for (const auto& binary : {(bin / "pls4d" / "pls4d").string() + " run --help",
                             (bin / "inference" / "inference").string() + " --help"}) {
    SCOPED_TRACE(binary);
    const auto unset = spinCounts(binary, "env -u OMP_WAIT_POLICY -u GOMP_SPINCOUNT -u PLS4D_RUNTIME_REEXEC",
                                  tmp.path() / "default.log");
    ASSERT_FALSE(unset.empty()) << "libgomp printed no GOMP_SPINCOUNT: " << readFile(tmp.path() / "default.log");
    EXPECT_EQ(unset.back(), "0");
    EXPECT_LE(unset.size(), 2u) << "re-executed more than once";
    const auto active = spinCounts(binary, "env -u PLS4D_RUNTIME_REEXEC -u GOMP_SPINCOUNT OMP_WAIT_POLICY=ACTIVE",
                                   tmp.path() / "active.log");
    ASSERT_FALSE(active.empty());
    for (const auto& count : active) EXPECT_NE(count, "0") << "the user's ACTIVE was overridden";
  }
}

INSTANTIATE_TEST_SUITE_P(AllServices, ServiceLifecycleTest,
                         ::testing::Values("scan_ingest", "ego_align", "volume_sampler", "inference", "tracker",
                                           "metrics_sink", "public_output"));

}  // namespace
}  // namespace pls4d
