#include "pls4d/model/blas_kernels.hpp"

#include <gtest/gtest.h>

#include <string>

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

TEST(BlasKernelsTest, ThisProcessRunsKernelsNoWeakerThanTheCpuSupports) {
  // ctest starts the tests without OPENBLAS_CORETYPE; a test process does not re-execute itself,
  // so this checks the detection on the machine at hand: either OpenBLAS already chose well, or
  // useFastBlasKernels would ask for a named core the CPU runs.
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
