#include "child_process_read.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdint>
#include <cstring>
#include <stdexcept>

#include "pls4d/core/error.hpp"

namespace pls4d::model::detail {
namespace {

bool writeAll(int fd, const char* data, std::size_t n) {
  while (n > 0) {
    const ssize_t w = ::write(fd, data, n);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return false;
    data += w;
    n -= static_cast<std::size_t>(w);
  }
  return true;
}

void putU32(std::string& out, std::uint32_t v) { out.append(reinterpret_cast<const char*>(&v), sizeof v); }

void putText(std::string& out, const std::string& s) {
  putU32(out, static_cast<std::uint32_t>(s.size()));
  out += s;
}

// The child's answer: 'O' + payload, or 'E' + code + where + message, or 'X' + what.
[[noreturn]] void childMain(int fd, const std::function<std::string()>& read) {
  for (int sig : {SIGSEGV, SIGBUS, SIGILL, SIGFPE, SIGABRT, SIGALRM, SIGPIPE}) std::signal(sig, SIG_DFL);
  alarm(60);
  std::string answer;
  try {
    answer = "O" + read();
  } catch (const Error& e) {
    answer = "E";
    putU32(answer, static_cast<std::uint32_t>(e.code()));
    putText(answer, e.where());
    putText(answer, e.message());
  } catch (const std::exception& e) {
    answer = "X";
    putText(answer, e.what());
  }
  writeAll(fd, answer.data(), answer.size());
  _exit(0);  // no exit handlers: they are the parent's
}

std::uint32_t takeU32(const std::string& in, std::size_t& at) {
  std::uint32_t v = 0;
  if (in.size() - at < sizeof v) throw std::out_of_range("short answer");
  std::memcpy(&v, in.data() + at, sizeof v);
  at += sizeof v;
  return v;
}

std::string takeText(const std::string& in, std::size_t& at) {
  const std::uint32_t n = takeU32(in, at);
  if (in.size() - at < n) throw std::out_of_range("short answer");
  std::string s = in.substr(at, n);
  at += n;
  return s;
}

}  // namespace

std::string runInChild(const std::function<std::string()>& read, std::size_t max_bytes, const std::string& where) {
  int fds[2];
  if (::pipe(fds) != 0) return read();
  const pid_t pid = fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    return read();
  }
  if (pid == 0) {
    ::close(fds[0]);
    childMain(fds[1], read);
  }
  ::close(fds[1]);
  std::string answer;
  bool too_large = false;
  char buf[1 << 16];
  for (;;) {
    const ssize_t r = ::read(fds[0], buf, sizeof buf);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) break;
    if (answer.size() + static_cast<std::size_t>(r) > max_bytes + 1) {
      too_large = true;
      ::kill(pid, SIGKILL);
      break;
    }
    answer.append(buf, static_cast<std::size_t>(r));
  }
  ::close(fds[0]);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (too_large) throw Error(ErrorCode::kModel, where, "more than " + std::to_string(max_bytes) + " bytes of content");
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    throw Error(ErrorCode::kModel, where,
                sig == SIGALRM ? std::string("the reader ran for 60 s")
                               : "the reader crashed on it (" + std::string(strsignal(sig)) + ", in a child process)");
  }
  try {
    if (answer.empty()) throw std::out_of_range("no answer");
    std::size_t at = 1;
    if (answer[0] == 'O') return answer.substr(1);
    if (answer[0] == 'E') {
      const auto code = static_cast<ErrorCode>(takeU32(answer, at));
      std::string w = takeText(answer, at);
      std::string message = takeText(answer, at);
      throw Error(code, std::move(w), message);
    }
    if (answer[0] == 'X') throw Error(ErrorCode::kModel, where, takeText(answer, at));
  } catch (const std::out_of_range&) {
  }
  throw Error(ErrorCode::kModel, where, "the reader's child process gave no answer");
}

}  // namespace pls4d::model::detail
