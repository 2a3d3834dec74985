// A main for the fuzz targets where libFuzzer is not available. libFuzzer comes with clang, and
// the product build, CI and a fresh machine use g++ only; with this driver the default build
// still links every target and ctest smoke-runs it: every seed file, then a fixed number of
// deterministic pseudo-random mutations of them, through LLVMFuzzerTestOneInput. It finds the
// shallow bugs and keeps the targets compiling and running; the coverage-guided search is
// scripts/fuzz's job.
//
//   fuzz_<name> [--mutations N] [--seed S] [--max-len BYTES] FILE_OR_DIR...
//
// A target reports a finding by crashing or by letting an exception escape; the driver then
// writes the input to smoke-crash-<name> in the working folder, says which input it was, and
// aborts, so the ctest fails with the input kept.
#include <algorithm>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <typeinfo>
#include <vector>

#include <fcntl.h>
#include <unistd.h>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);
extern "C" __attribute__((weak)) int LLVMFuzzerInitialize(int* argc, char*** argv);

namespace {

using Bytes = std::vector<std::uint8_t>;

// splitmix64: the same sequence on every machine and compiler, unlike std:: distributions.
struct Rng {
  std::uint64_t state;
  std::uint64_t next() {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  std::size_t below(std::size_t n) { return n == 0 ? 0 : static_cast<std::size_t>(next() % n); }
};

// The input being run, for the crash handlers.
const Bytes* g_current = nullptr;
char g_crash_file[256] = "smoke-crash";

void saveCurrent() {
  if (g_current == nullptr) return;
  const int fd = ::open(g_crash_file, O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) return;
  const std::uint8_t* p = g_current->data();
  std::size_t left = g_current->size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n <= 0) break;
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  ::close(fd);
}

extern "C" void onFatalSignal(int sig) {
  saveCurrent();
  const char msg[] = "fuzz smoke: fatal signal; input saved\n";
  (void)!::write(2, msg, sizeof msg - 1);
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

void run(const Bytes& input, const std::string& what) {
  g_current = &input;
  try {
    LLVMFuzzerTestOneInput(input.data(), input.size());
  } catch (const std::exception& e) {
    saveCurrent();
    std::fprintf(stderr, "fuzz smoke: %s: uncaught %s: %s (input saved to %s)\n", what.c_str(),
                 typeid(e).name(), e.what(), g_crash_file);
    std::abort();
  } catch (...) {
    saveCurrent();
    std::fprintf(stderr, "fuzz smoke: %s: uncaught non-std exception (input saved to %s)\n", what.c_str(),
                 g_crash_file);
    std::abort();
  }
  g_current = nullptr;
}

Bytes readFile(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return Bytes(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// Values that sit on the edges parsers get wrong: zero, sign bits, all ones, lengths.
const std::uint32_t kInteresting[] = {0, 1, 0x7f, 0x80, 0xff, 0x7fff, 0x8000, 0xffff,
                                      0x7fffffff, 0x80000000u, 0xffffffffu, 16, 24, 64, 4096};
const char* const kTokens[] = {"\n", " ", ":", "-", "[", "]", "{", "}", "nan", "inf", "-1", "1e308",
                               "0x", "~", "null", "''", "&a", "*a", "!!", "e-", "99999999999999999999"};

void mutate(Bytes& b, const std::vector<Bytes>& seeds, Rng& rng, std::size_t max_len) {
  const std::size_t steps = 1 + rng.below(6);
  for (std::size_t s = 0; s < steps; ++s) {
    switch (rng.below(9)) {
      case 0:  // flip a bit
        if (!b.empty()) b[rng.below(b.size())] ^= static_cast<std::uint8_t>(1u << rng.below(8));
        break;
      case 1:  // a random byte
        if (!b.empty()) b[rng.below(b.size())] = static_cast<std::uint8_t>(rng.next());
        break;
      case 2:  // insert a random byte
        b.insert(b.begin() + static_cast<std::ptrdiff_t>(rng.below(b.size() + 1)),
                 static_cast<std::uint8_t>(rng.next()));
        break;
      case 3: {  // erase a range
        if (b.empty()) break;
        const std::size_t at = rng.below(b.size());
        const std::size_t n = 1 + rng.below(std::min<std::size_t>(16, b.size() - at));
        b.erase(b.begin() + static_cast<std::ptrdiff_t>(at), b.begin() + static_cast<std::ptrdiff_t>(at + n));
        break;
      }
      case 4: {  // an interesting 1, 2 or 4-byte value
        const std::uint32_t v = kInteresting[rng.below(std::size(kInteresting))];
        const std::size_t width = std::size_t{1} << rng.below(3);
        if (b.size() < width) break;
        std::memcpy(b.data() + rng.below(b.size() - width + 1), &v, width);
        break;
      }
      case 5: {  // insert a token that text formats treat specially
        const char* t = kTokens[rng.below(std::size(kTokens))];
        b.insert(b.begin() + static_cast<std::ptrdiff_t>(rng.below(b.size() + 1)), t, t + std::strlen(t));
        break;
      }
      case 6: {  // duplicate a range
        if (b.empty()) break;
        const std::size_t at = rng.below(b.size());
        const std::size_t n = 1 + rng.below(std::min<std::size_t>(64, b.size() - at));
        const Bytes piece(b.begin() + static_cast<std::ptrdiff_t>(at), b.begin() + static_cast<std::ptrdiff_t>(at + n));
        b.insert(b.begin() + static_cast<std::ptrdiff_t>(rng.below(b.size() + 1)), piece.begin(), piece.end());
        break;
      }
      case 7:  // truncate
        b.resize(rng.below(b.size() + 1));
        break;
      default: {  // splice: the head of this input, the tail of another seed
        const Bytes& other = seeds[rng.below(seeds.size())];
        const std::size_t cut = rng.below(b.size() + 1);
        const std::size_t from = rng.below(other.size() + 1);
        b.resize(cut);
        b.insert(b.end(), other.begin() + static_cast<std::ptrdiff_t>(from), other.end());
        break;
      }
    }
  }
  if (b.size() > max_len) b.resize(max_len);
}

[[noreturn]] void usage(const char* argv0) {
  std::fprintf(stderr, "usage: %s [--mutations N] [--seed S] [--max-len BYTES] FILE_OR_DIR...\n", argv0);
  std::exit(2);
}

}  // namespace

int main(int argc, char** argv) {
  if (LLVMFuzzerInitialize) LLVMFuzzerInitialize(&argc, &argv);
  std::size_t mutations = 2000;
  std::uint64_t seed = 1;
  std::size_t max_len = 1 << 20;
  std::vector<std::filesystem::path> files;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::uint64_t {
      if (i + 1 >= argc) usage(argv[0]);
      return std::strtoull(argv[++i], nullptr, 10);
    };
    if (a == "--mutations") {
      mutations = value();
    } else if (a == "--seed") {
      seed = value();
    } else if (a == "--max-len") {
      max_len = value();
    } else if (!a.empty() && a[0] == '-') {
      usage(argv[0]);
    } else if (std::filesystem::is_directory(a)) {
      for (const auto& e : std::filesystem::recursive_directory_iterator(a))
        if (e.is_regular_file()) files.push_back(e.path());
    } else {
      files.emplace_back(a);
    }
  }
  std::sort(files.begin(), files.end());  // directory order differs between machines

  const std::string name = std::filesystem::path(argv[0]).filename().string();
  std::snprintf(g_crash_file, sizeof g_crash_file, "smoke-crash-%s", name.c_str());
#ifndef __SANITIZE_ADDRESS__  // AddressSanitizer's own handlers report more; keep them
  for (int sig : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT}) std::signal(sig, onFatalSignal);
#endif

  std::vector<Bytes> seeds{Bytes{}};  // the empty input is always one
  for (const auto& f : files) seeds.push_back(readFile(f));
  for (std::size_t i = 0; i < seeds.size(); ++i) run(seeds[i], i == 0 ? "empty input" : files[i - 1].string());

  Rng rng{seed};
  for (std::size_t m = 0; m < mutations; ++m) {
    Bytes b = seeds[rng.below(seeds.size())];
    mutate(b, seeds, rng, max_len);
    run(b, "mutation " + std::to_string(m) + " (--seed " + std::to_string(seed) + ")");
  }
  std::printf("%s: %zu seed inputs and %zu mutations, no finding\n", name.c_str(), seeds.size(), mutations);
  return 0;
}
