#include "block_gemm.hpp"

#include <dnnl.h>
#include <torch/torch.h>

#include <string>

#include "pls4d/core/error.hpp"

namespace pls4d::model::detail {

void blockGemm(bool trans_a, bool trans_b, int64_t m, int64_t n, int64_t k, const float* a, int64_t lda,
               const float* b, int64_t ldb, float beta, float* c, int64_t ldc) {
  if (m == 0 || n == 0) return;
  const dnnl_status_t status = dnnl_sgemm(trans_a ? 'T' : 'N', trans_b ? 'T' : 'N', m, n, k, 1.0f, a, lda, b, ldb,
                                          beta, c, ldc);
  if (status != dnnl_success) {
    throw Error(ErrorCode::kModel, "kpconv: oneDNN sgemm",
                "failed with status " + std::to_string(static_cast<int>(status)) + " for [" + std::to_string(m) +
                    "," + std::to_string(k) + "] x [" + std::to_string(k) + "," + std::to_string(n) + "]");
  }
}

void blockGemm(bool trans_a, bool trans_b, int64_t m, int64_t n, int64_t k, const double* a, int64_t lda,
               const double* b, int64_t ldb, double beta, double* c, int64_t ldc) {
  if (m == 0 || n == 0) return;
  const auto view = [](const double* p, int64_t rows, int64_t cols, int64_t ld, bool trans) {
    const auto t = torch::from_blob(const_cast<double*>(p), {rows, cols}, {ld, 1}, torch::kDouble);
    return trans ? t.t() : t;
  };
  const torch::Tensor lhs = view(a, trans_a ? k : m, trans_a ? m : k, lda, trans_a);
  const torch::Tensor bt = view(b, trans_b ? n : k, trans_b ? k : n, ldb, trans_b);
  torch::Tensor ct = torch::from_blob(c, {m, n}, {ldc, 1}, torch::kDouble);
  if (beta == 0.0) {
    at::mm_out(ct, lhs, bt);
  } else {
    ct.mul_(beta).addmm_(lhs, bt);
  }
}

}  // namespace pls4d::model::detail
