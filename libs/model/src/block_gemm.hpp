#pragma once
// Row-major GEMM on one block of rows, called from inside the KPConv operator's parallel loop.
//
// float goes to oneDNN's sgemm (libdnnl, the library LibTorch itself links): for the operator's
// skinny shapes ([rows, K*Cin] x [K*Cin, Cout], Cout = 64) it runs 1.6-1.9x faster than OpenBLAS
// 0.3.21 here, and inside an OpenMP parallel region it runs single-threaded in the calling
// thread, so every thread multiplies its own L2-resident block. double (only the gradient
// tests use it) goes through at::mm.
#include <cstdint>

namespace pls4d::model::detail {

// C[m, n] = beta * C + op(A) op(B), op(X) = X or X^T; lda/ldb/ldc are row strides.
void blockGemm(bool trans_a, bool trans_b, int64_t m, int64_t n, int64_t k, const float* a, int64_t lda,
               const float* b, int64_t ldb, float beta, float* c, int64_t ldc);
void blockGemm(bool trans_a, bool trans_b, int64_t m, int64_t n, int64_t k, const double* a, int64_t lda,
               const double* b, int64_t ldb, double beta, double* c, int64_t ldc);

}  // namespace pls4d::model::detail
