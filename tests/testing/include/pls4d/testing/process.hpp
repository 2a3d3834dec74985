#pragma once
// What the process-level tests (CLIs, services, launch) all need: run a shell command, read what
// it wrote, edit a copied configuration file.
#include <filesystem>
#include <string>

namespace pls4d::testing {

// Exit status of `sh -c command` (-1 when it did not exit normally).
int runShell(const std::string& command);

struct CommandResult {
  int rc = -1;
  std::string out;  // stdout and stderr together
};
// Runs command with stdout and stderr into `log`, and returns both with the exit status.
CommandResult runLogged(const std::string& command, const std::filesystem::path& log);

// The whole file ("" when it cannot be read).
std::string readFile(const std::filesystem::path& path);

// Replaces every match of the regex `pattern` in the file; returns false when nothing matched
// (callers ASSERT on it, so a changed default cannot make a test silently test nothing).
bool replaceInFile(const std::filesystem::path& path, const std::string& pattern, const std::string& with);

}  // namespace pls4d::testing
