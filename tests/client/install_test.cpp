// The client as a user gets it: `cmake --install --component pls4d_client` into a fresh prefix
// installs the client alone; libs/client/examples/pls4d_listen then configures and builds out of
// the tree against that prefix only (find_package(pls4d_client)), and, run against a publisher
// (loopback config, domain 41), prints the point and instance counts of what was published.
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "pls4d/testing/test_paths.hpp"
#include "test_publisher.hpp"

extern char** environ;

namespace fs = std::filesystem;

namespace pls4d_client_test {
namespace {

constexpr std::uint32_t kDomain = 41;

std::string readFile(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string listing(const std::set<std::string>& files) {
  std::string all;
  for (const auto& f : files) all += f + "\n";
  return all;
}

int sh(const std::string& cmd, const fs::path& log) {
  const int status = std::system((cmd + " > " + log.string() + " 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

class InstallTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const int rc = sh(std::string("\"") + PLS4D_CMAKE_COMMAND + "\" --install \"" + PLS4D_BUILD_DIR +
                          "\" --component pls4d_client --prefix " + prefix().string(),
                      tmp_.path() / "install.log");
    ASSERT_EQ(rc, 0) << readFile(tmp_.path() / "install.log");
  }
  fs::path prefix() const { return tmp_.path() / "prefix"; }

  pls4d::testing::TempDir tmp_{"pls4d-client-install"};
};

TEST_F(InstallTest, TheComponentInstallsTheClientAndNothingElse) {
  std::set<std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(prefix()))
    if (!e.is_directory()) files.insert(e.path().lexically_relative(prefix()).string());  // relative() would follow the .so links
  const std::vector<std::string> expected = {
      "include/pls4d_client/listener.hpp",
      "share/pls4d_client/labelled_points.idl",
      "share/pls4d_client/examples/pls4d_listen/CMakeLists.txt",
      "share/pls4d_client/examples/pls4d_listen/main.cpp",
      "lib/cmake/pls4d_client/pls4d_clientConfig.cmake",
      "lib/cmake/pls4d_client/pls4d_clientConfigVersion.cmake",
      "lib/cmake/pls4d_client/pls4d_clientTargets.cmake",
      "lib/libpls4d_client.so",
  };
  for (const auto& f : expected) EXPECT_TRUE(files.count(f)) << f << " not installed; installed:\n" << listing(files);
  for (const auto& f : files) EXPECT_NE(f.find("pls4d_client"), std::string::npos) << f << ": not part of the client";
  EXPECT_LE(files.size(), expected.size() + 4) << listing(files);  // + the library's versioned names, per-config targets
}

TEST_F(InstallTest, TheExampleBuildsOutOfTreeAndCountsWhatWasPublished) {
  const fs::path build = tmp_.path() / "build";
  const std::string configure =
      std::string("\"") + PLS4D_CMAKE_COMMAND + "\" -S " + PLS4D_SOURCE_DIR + "/libs/client/examples/pls4d_listen -B " +
      build.string() + " -G Ninja -DCMAKE_MAKE_PROGRAM=" + PLS4D_MAKE_PROGRAM + " -DCMAKE_CXX_COMPILER=" +
      PLS4D_CXX_COMPILER + " -DCMAKE_C_COMPILER=" + PLS4D_C_COMPILER +
      " -DCMAKE_BUILD_TYPE=Release -DCMAKE_EXPORT_COMPILE_COMMANDS=ON -DCMAKE_PREFIX_PATH=" + prefix().string()
#if defined(__SANITIZE_ADDRESS__)
      // An instrumented client library (scripts/test --sanitize) needs an instrumented program.
      + " -DCMAKE_CXX_FLAGS=-fsanitize=address,undefined -DCMAKE_EXE_LINKER_FLAGS=-fsanitize=address,undefined"
#endif
      ;
  ASSERT_EQ(sh(configure, tmp_.path() / "configure.log"), 0) << readFile(tmp_.path() / "configure.log");
  ASSERT_EQ(sh(std::string("\"") + PLS4D_CMAKE_COMMAND + "\" --build " + build.string(), tmp_.path() / "build.log"), 0)
      << readFile(tmp_.path() / "build.log");
  // Built from the prefix alone: no include path into the project's sources.
  const std::string commands = readFile(build / "compile_commands.json");
  EXPECT_EQ(commands.find(std::string("-I") + PLS4D_SOURCE_DIR), std::string::npos) << commands;
  EXPECT_NE(commands.find("-isystem " + (prefix() / "include").string()), std::string::npos) << commands;

  // Run it against the test publisher until it has printed --count scans.
  const std::string topic = uniqueTopic("listen");
  const fs::path out = tmp_.path() / "listen.out";
  const fs::path pcd = tmp_.path() / "pcd";
  fs::create_directories(pcd);
  std::vector<std::string> args = {(build / "pls4d_listen").string(), "--domain", std::to_string(kDomain),
                                   "--topic", topic, "--count", "2", "--timeout", "30", "--reliable",
                                   "--pcd-dir", pcd.string()};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  pid_t pid = -1;
  ASSERT_EQ(posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&actions);

  TestPublisher publisher(kDomain, topic);
  const auto points = samplePoints();
  int status = 0;
  bool exited = false;
  if (publisher.waitForReader(std::chrono::seconds(30))) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    for (int k = 1; !exited && std::chrono::steady_clock::now() < deadline; ++k) {
      TestCloud cloud = pls4dLayout(points);
      cloud.sec = 100 + k;
      publisher.publish(cloud);
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      exited = waitpid(pid, &status, WNOHANG) == pid;
    }
  }
  if (!exited) {
    kill(pid, SIGKILL);
    waitpid(pid, &status, 0);
  }
  const std::string output = readFile(out);
  ASSERT_TRUE(exited) << "pls4d_listen did not finish:\n" << output;
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << output;

  // Two blocks, each with the published totals and exactly the published per-class counts.
  const auto counts = classCounts(points);
  std::size_t instances = 0;
  for (const auto& [cls, c] : counts) instances += c.second;
  std::istringstream lines(output);
  std::vector<std::string> headers;
  std::vector<std::set<std::string>> blocks;
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("scan ", 0) == 0) {
      headers.push_back(line);
      blocks.emplace_back();
    } else if (line.rfind("  ", 0) == 0 && !blocks.empty()) {
      blocks.back().insert(line);
    }
  }
  ASSERT_EQ(headers.size(), 2u) << output;
  std::set<std::string> expected;
  for (const auto& [cls, c] : counts) {
    std::string line = "  " + std::to_string(cls) + " ";
    line += cls == 10 ? "car" : cls == 30 ? "person" : cls == 40 ? "road" : "vegetation";
    line += ": " + std::to_string(c.first) + " points";
    if (c.second > 0) line += ", " + std::to_string(c.second) + " instances";
    expected.insert(line);
  }
  for (std::size_t b = 0; b < headers.size(); ++b) {
    EXPECT_NE(headers[b].find("frame velodyne, " + std::to_string(points.size()) + " points, " +
                              std::to_string(instances) + " instances"),
              std::string::npos)
        << headers[b];
    EXPECT_EQ(blocks[b], expected) << output;
  }
  // --pcd-dir: one binary PCD a scan with PointXYZRGBL's fields.
  for (const char* name : {"000000.pcd", "000001.pcd"}) {
    const std::string pcd_text = readFile(pcd / name);
    EXPECT_NE(pcd_text.find("FIELDS x y z rgba label"), std::string::npos) << name;
    EXPECT_NE(pcd_text.find("POINTS " + std::to_string(points.size())), std::string::npos) << name;
    EXPECT_NE(pcd_text.find("DATA binary"), std::string::npos) << name;
  }
}

TEST(ListenExampleTest, AnswersHelpAndRefusesBadArguments) {
  pls4d::testing::TempDir tmp_("pls4d-listen");
  // The in-tree build of the example: --help, and a bad argument is exit 2 with the usage.
  const fs::path bin = fs::path(PLS4D_BUILD_DIR) / "libs" / "client" / "examples" / "pls4d_listen" / "pls4d_listen";
  EXPECT_EQ(sh(bin.string() + " --help", tmp_.path() / "help.log"), 0);
  EXPECT_NE(readFile(tmp_.path() / "help.log").find("--pcd-dir"), std::string::npos);
  EXPECT_EQ(sh(bin.string() + " --count many", tmp_.path() / "bad.log"), 2);
  EXPECT_NE(readFile(tmp_.path() / "bad.log").find("'--count'"), std::string::npos) << readFile(tmp_.path() / "bad.log");
}

}  // namespace
}  // namespace pls4d_client_test
