#include "pls4d/testing/process.hpp"

#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <regex>
#include <sstream>

namespace pls4d::testing {

int runShell(const std::string& command) {
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

CommandResult runLogged(const std::string& command, const std::filesystem::path& log) {
  CommandResult r;
  r.rc = runShell(command + " > '" + log.string() + "' 2>&1");
  r.out = readFile(log);
  return r;
}

std::string readFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

bool replaceInFile(const std::filesystem::path& path, const std::string& pattern, const std::string& with) {
  const std::string text = readFile(path);
  const std::string out = std::regex_replace(text, std::regex(pattern), with);
  if (out == text) return false;
  std::ofstream(path, std::ios::binary) << out;
  return true;
}

}  // namespace pls4d::testing
