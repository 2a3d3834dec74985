#include "pls4d/model/blas_kernels.hpp"

#include <dlfcn.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <map>
#include <string>
#include <vector>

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

std::vector<EnvironmentVariable> tensorEnvironmentToSet(const RuntimeFacts& facts) {
  std::vector<EnvironmentVariable> set;
  if (!facts.keep_blas_core && !facts.has_blas_coretype) {
    const std::string better = betterBlasCore(facts.loaded_blas_core, facts.units);
    if (!better.empty()) set.push_back({"OPENBLAS_CORETYPE", better});
  }
  // libgomp's default spins in every barrier: when anything else wants a core (the other services,
  // a build) the network became 5-13x slower (libs/model/README.md). A user's choice wins.
  if (!facts.has_omp_wait_policy) set.push_back({"OMP_WAIT_POLICY", "PASSIVE"});
  return set;
}

void useFastTensorRuntime(char** argv) {
  // Set by the re-executed process: never exec twice, whatever the libraries then report.
  if (std::getenv("PLS4D_RUNTIME_REEXEC")) return;
  RuntimeFacts facts;
  facts.keep_blas_core = std::getenv("PLS4D_KEEP_BLAS_CORE") != nullptr;
  facts.has_blas_coretype = std::getenv("OPENBLAS_CORETYPE") != nullptr;
  facts.has_omp_wait_policy = std::getenv("OMP_WAIT_POLICY") != nullptr;
  facts.loaded_blas_core = loadedBlasCore();
  facts.units = detectCpuVectorUnits();
  const auto set = tensorEnvironmentToSet(facts);
  if (set.empty()) return;
  for (const auto& v : set) setenv(v.name.c_str(), v.value.c_str(), 1);
  setenv("PLS4D_RUNTIME_REEXEC", "1", 1);
  // The binary's own path, not /proc/self/exe, so that ps and top show its name.
  char path[4096];
  const ssize_t len = readlink("/proc/self/exe", path, sizeof(path) - 1);
  if (len > 0) {
    path[len] = '\0';
    execv(path, argv);
  }
  std::string what;
  for (const auto& v : set) what += (what.empty() ? "" : " ") + v.name + "=" + v.value;
  spdlog::warn("re-executing with {} failed ({}): the network may run several times slower. Set {} before starting.",
               what, std::strerror(errno), what);
}

}  // namespace pls4d::model
