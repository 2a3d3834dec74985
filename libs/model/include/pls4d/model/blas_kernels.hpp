#pragma once
#include <string>

namespace pls4d::model {

// OpenBLAS picks its kernels from the CPU model when the library loads, before main. Debian 12's
// OpenBLAS 0.3.21 does not know the Xeons of these machines (Sapphire Rapids behind a
// hypervisor) and falls back to its Prescott (SSE3) kernels: a 30k x 960 x 64 GEMM runs at
// 26 GFLOP/s instead of 105 with the SkylakeX kernels. Only OPENBLAS_CORETYPE, present when the
// process starts, changes the choice, so processes that run tensors re-execute themselves once
// with it set (useFastBlasKernels).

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

// Call first thing in main of a process that runs tensors. When OpenBLAS loaded weaker kernels
// than the CPU supports and neither OPENBLAS_CORETYPE nor PLS4D_KEEP_BLAS_CORE is set, re-executes
// the binary with the same arguments (same pid) and OPENBLAS_CORETYPE set, and OMP_WAIT_POLICY
// PASSIVE unless set. Returns when there is nothing to do or the exec failed (then the slow
// kernels are kept, with a warning).
void useFastBlasKernels(char** argv);

}  // namespace pls4d::model
