#pragma once
#include <string>
#include <vector>

namespace pls4d::model {

// OpenBLAS picks its kernels from the CPU model when the library loads, before main. Debian 12's
// OpenBLAS 0.3.21 does not know the Xeons of these machines (Sapphire Rapids behind a
// hypervisor) and falls back to its Prescott (SSE3) kernels: a 30k x 960 x 64 GEMM runs at
// 26 GFLOP/s instead of 105 with the SkylakeX kernels. Only OPENBLAS_CORETYPE, present when the
// process starts, changes the choice, so processes that run tensors re-execute themselves once
// with it set (useFastTensorRuntime), and with OpenMP's waits made passive.

struct CpuVectorUnits {
  bool avx512 = false;  // F, BW, VL and DQ: what OpenBLAS's SkylakeX kernels use
  bool avx2_fma = false;
};

CpuVectorUnits detectCpuVectorUnits();

// The OpenBLAS core in use ("" when the process's BLAS is not OpenBLAS).
std::string loadedBlasCore();

// The core to ask for instead of `loaded` on a CPU with `units`, or "" to keep `loaded`.
// Only known weaker cores are replaced; an unknown name (a newer OpenBLAS) is kept.
std::string betterBlasCore(const std::string& loaded, const CpuVectorUnits& units);

// What a tensor process finds when it starts.
struct RuntimeFacts {
  std::string loaded_blas_core;  // loadedBlasCore()
  CpuVectorUnits units;
  bool has_blas_coretype = false;    // OPENBLAS_CORETYPE is set
  bool keep_blas_core = false;       // PLS4D_KEEP_BLAS_CORE is set
  bool has_omp_wait_policy = false;  // OMP_WAIT_POLICY is set
};

struct EnvironmentVariable {
  std::string name, value;
};

// The variables to set before OpenBLAS and libgomp load (empty: start as is): OPENBLAS_CORETYPE
// when OpenBLAS loaded weaker kernels than the CPU runs, OMP_WAIT_POLICY=PASSIVE unless set.
std::vector<EnvironmentVariable> tensorEnvironmentToSet(const RuntimeFacts& facts);

// Call first thing in main of a process that runs tensors. Both libraries read their settings
// once, when they load, before main; so when tensorEnvironmentToSet asks for anything, this
// re-executes the binary with the same arguments (same pid) and those variables set. Returns when
// there is nothing to do or the exec failed (then with a warning).
void useFastTensorRuntime(char** argv);

}  // namespace pls4d::model
