// pls4d_listen against the project's own publisher: `pls4d run --publish` (oracle backend, a
// synthetic sequence, loopback config, domain 43). Every scan the example prints has exactly the
// point, class and instance counts of the prediction file pls4d wrote for that scan.
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "pls4d/kitti/files.hpp"
#include "pls4d/testing/test_paths.hpp"

namespace fs = std::filesystem;

namespace pls4d {
namespace {

constexpr int kDomain = 43;
constexpr int kFrames = 4;

std::string readFile(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

int sh(const std::string& cmd, const fs::path& log) {
  const int status = std::system((cmd + " > " + log.string() + " 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// "N points, K instances" and the class lines pls4d_listen prints for these labels, without names.
std::pair<std::string, std::set<std::string>> expectedBlock(const std::vector<std::uint32_t>& labels) {
  std::map<std::uint32_t, std::size_t> points;
  std::map<std::uint32_t, std::set<std::uint32_t>> instances;
  for (auto l : labels) {
    ++points[l & 0xFFFFu];
    if (l >> 16) instances[l & 0xFFFFu].insert(l >> 16);
  }
  std::size_t total = 0;
  for (const auto& [c, ids] : instances) total += ids.size();
  std::set<std::string> lines;
  for (const auto& [c, n] : points) {
    std::string line = std::to_string(c) + ": " + std::to_string(n) + " points";
    if (instances.count(c)) line += ", " + std::to_string(instances[c].size()) + " instances";
    lines.insert(line);
  }
  return {std::to_string(labels.size()) + " points, " + std::to_string(total) + " instances", lines};
}

TEST(ClientPipelineTest, ListenPrintsWhatPls4dRunPublishes) {
  const testing::TempDir tmp("pls4d-client-pipeline");
  const std::string pls4d = (testing::binaryDir() / "services" / "pls4d" / "pls4d").string();
  const fs::path data = tmp.path() / "data", out = tmp.path() / "run", listen_out = tmp.path() / "listen.out";
  ASSERT_EQ(sh(pls4d + " synth --out " + data.string() + " --frames " + std::to_string(kFrames), tmp.path() / "synth.log"),
            0)
      << readFile(tmp.path() / "synth.log");
  // Best effort as pls4d publishes; --count 2 of 4 scans leaves room for a lost one.
  const fs::path listen = testing::binaryDir() / "libs" / "client" / "examples" / "pls4d_listen" / "pls4d_listen";
  const std::string listen_cmd = listen.string() + " --domain " + std::to_string(kDomain) + " --count 2 --timeout 60 > " +
                                 listen_out.string() + " 2>&1 & echo $! > " + (tmp.path() / "listen.pid").string();
  ASSERT_EQ(std::system(listen_cmd.c_str()), 0);
  const int run_rc = sh(pls4d + " run --dataset " + data.string() + " --out " + out.string() +
                            " --backend oracle --publish --domain " + std::to_string(kDomain) + " --publish-wait-readers 1",
                        tmp.path() / "run.log");
  const pid_t pid = std::stoi(readFile(tmp.path() / "listen.pid"));
  for (int i = 0; i < 100 && kill(pid, 0) == 0; ++i) usleep(100 * 1000);  // it exits after --count scans
  if (kill(pid, 0) == 0) kill(pid, SIGKILL);
  ASSERT_EQ(run_rc, 0) << readFile(tmp.path() / "run.log");
  const std::string output = readFile(listen_out);

  std::vector<std::pair<std::string, std::set<std::string>>> expected;
  for (int i = 0; i < kFrames; ++i)
    expected.push_back(expectedBlock(
        kitti::readLabels(out / "sequences" / "00" / "predictions" / (kitti::frameName(i) + ".label"))));
  std::vector<std::pair<std::string, std::set<std::string>>> printed;
  std::istringstream lines(output);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("scan ", 0) == 0) {
      printed.push_back({line, {}});
    } else if (line.rfind("  ", 0) == 0 && !printed.empty()) {
      // "  10 car: 376 points, 5 instances" -> "10: 376 points, 5 instances"
      const auto space = line.find(' ', 2), colon = line.find(':');
      printed.back().second.insert(line.substr(2, space - 2) + line.substr(colon));
    }
  }
  ASSERT_EQ(printed.size(), 2u) << output << readFile(tmp.path() / "run.log");
  for (const auto& [header, classes] : printed) {
    bool found = false;
    for (const auto& [totals, lines_expected] : expected)
      found = found || (header.find(totals) != std::string::npos && classes == lines_expected);
    EXPECT_TRUE(found) << "no prediction file has the counts of\n" << header << "\n" << output;
  }
}

}  // namespace
}  // namespace pls4d
