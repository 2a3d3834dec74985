#include "pls4d/model/blas_kernels.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace pls4d::model {
namespace {

TEST(BlasKernelsTest, AsksForTheWidestKernelsTheCpuRuns) {
  const CpuVectorUnits avx512{true, true}, avx2{false, true};
  EXPECT_EQ(betterBlasCore("Prescott", avx512), "SkylakeX");  // what Debian 12's OpenBLAS picks here
  EXPECT_EQ(betterBlasCore("Nehalem", avx2), "Haswell");
  EXPECT_EQ(betterBlasCore("Sandybridge", avx512), "SkylakeX");
  EXPECT_EQ(betterBlasCore("Haswell", avx512), "SkylakeX");
}

TEST(BlasKernelsTest, KeepsKernelsThatAreAsGoodOrUnknown) {
  const CpuVectorUnits avx512{true, true}, avx2{false, true}, sse{false, false};
  EXPECT_EQ(betterBlasCore("SkylakeX", avx512), "");
  EXPECT_EQ(betterBlasCore("Cooperlake", avx512), "");
  EXPECT_EQ(betterBlasCore("Haswell", avx2), "");
  EXPECT_EQ(betterBlasCore("Zen", avx2), "");
  EXPECT_EQ(betterBlasCore("Prescott", sse), "");  // nothing better to run
  EXPECT_EQ(betterBlasCore("SomeFutureCore", avx512), "");
  EXPECT_EQ(betterBlasCore("", avx512), "");  // not OpenBLAS
}

std::string describe(const std::vector<EnvironmentVariable>& set) {
  std::string out;
  for (const auto& v : set) out += (out.empty() ? "" : " ") + v.name + "=" + v.value;
  return out;
}

TEST(TensorRuntimeTest, SetsPassiveWaitsAndBetterKernelsOnlyWhereTheUserLeftThemOpen) {
  RuntimeFacts zen;  // an AVX2 CPU whose kernels OpenBLAS chose well: only the waits change
  zen.loaded_blas_core = "Zen";
  zen.units = {false, true};
  EXPECT_EQ(describe(tensorEnvironmentToSet(zen)), "OMP_WAIT_POLICY=PASSIVE");
  zen.has_omp_wait_policy = true;
  EXPECT_EQ(describe(tensorEnvironmentToSet(zen)), "");  // nothing to do: no re-execution

  RuntimeFacts xeon;  // Sapphire Rapids that OpenBLAS 0.3.21 takes for a Prescott
  xeon.loaded_blas_core = "Prescott";
  xeon.units = {true, true};
  EXPECT_EQ(describe(tensorEnvironmentToSet(xeon)), "OPENBLAS_CORETYPE=SkylakeX OMP_WAIT_POLICY=PASSIVE");
  xeon.has_blas_coretype = true;  // the user's OPENBLAS_CORETYPE wins
  EXPECT_EQ(describe(tensorEnvironmentToSet(xeon)), "OMP_WAIT_POLICY=PASSIVE");
  xeon.has_blas_coretype = false;
  xeon.keep_blas_core = true;
  xeon.has_omp_wait_policy = true;
  EXPECT_EQ(describe(tensorEnvironmentToSet(xeon)), "");
}

TEST(BlasKernelsTest, ThisProcessRunsKernelsNoWeakerThanTheCpuSupports) {
  // ctest starts the tests without OPENBLAS_CORETYPE; a test process does not re-execute itself,
  // so this checks the detection on the machine at hand: either OpenBLAS already chose well, or
  // useFastTensorRuntime would ask for a named core the CPU runs.
  const std::string loaded = loadedBlasCore();
  if (loaded.empty()) GTEST_SKIP() << "the system BLAS is not OpenBLAS";
  const auto units = detectCpuVectorUnits();
  const std::string better = betterBlasCore(loaded, units);
  if (!better.empty()) {
    EXPECT_TRUE(better == "SkylakeX" ? units.avx512 : units.avx2_fma) << better;
  }
}

}  // namespace
}  // namespace pls4d::model
