#include "pls4d/model/blas_kernels.hpp"

#include <dlfcn.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <map>

namespace pls4d::model {

CpuVectorUnits detectCpuVectorUnits() {
  __builtin_cpu_init();
  CpuVectorUnits u;
  u.avx512 = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
             __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx512dq");
  u.avx2_fma = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  return u;
}

std::string loadedBlasCore() {
  // Looked up at run time: the system BLAS may be the reference one, which lacks the symbol.
  using CoreName = char* (*)();
  const auto fn = reinterpret_cast<CoreName>(dlsym(RTLD_DEFAULT, "openblas_get_corename"));
  const char* name = fn ? fn() : nullptr;
  return name ? std::string(name) : std::string();
}

std::string betterBlasCore(const std::string& loaded, const CpuVectorUnits& units) {
  // OpenBLAS's x86-64 core names, by the vector units their SGEMM kernels use.
  static const std::map<std::string, int> rank = {
      {"Prescott", 0},   {"Core2", 0},       {"Penryn", 0},        {"Dunnington", 0},  {"Nehalem", 0},
      {"Atom", 0},       {"Barcelona", 0},   {"Bobcat", 0},        {"Sandybridge", 1}, {"Bulldozer", 1},
      {"Piledriver", 1}, {"Steamroller", 1}, {"Excavator", 1},     {"Haswell", 2},     {"Zen", 2},
      {"SkylakeX", 3},   {"Cooperlake", 3},  {"SapphireRapids", 3}};
  const auto it = rank.find(loaded);
  if (it == rank.end()) return "";
  if (units.avx512 && it->second < 3) return "SkylakeX";
  if (units.avx2_fma && it->second < 2) return "Haswell";
  return "";
}

void useFastBlasKernels(char** argv) {
  if (std::getenv("PLS4D_KEEP_BLAS_CORE")) return;
  // Set by the re-executed process: never exec twice, whatever OpenBLAS then reports.
  if (std::getenv("PLS4D_BLAS_REEXEC")) return;
  const std::string loaded = loadedBlasCore();
  const std::string better = std::getenv("OPENBLAS_CORETYPE") ? "" : betterBlasCore(loaded, detectCpuVectorUnits());
  if (better.empty()) return;
  setenv("OPENBLAS_CORETYPE", better.c_str(), 1);
  setenv("PLS4D_BLAS_REEXEC", "1", 1);
  // OpenMP reads its wait policy at the same moment: spinning waits made the network 3-7x slower
  // on these shared cores (libs/model/README.md), so passive unless the user chose.
  setenv("OMP_WAIT_POLICY", "PASSIVE", 0);
  // The binary's own path, not /proc/self/exe, so that ps and top show its name.
  char path[4096];
  const ssize_t len = readlink("/proc/self/exe", path, sizeof(path) - 1);
  if (len > 0) {
    path[len] = '\0';
    execv(path, argv);
  }
  spdlog::warn(
      "OpenBLAS runs its {} kernels on a CPU that supports {}; re-executing with OPENBLAS_CORETYPE={} "
      "failed ({}): GEMMs will be about 4x slower. Set OPENBLAS_CORETYPE={} before starting.",
      loaded, better, better, std::strerror(errno), better);
}

}  // namespace pls4d::model
