#include "pls4d/model/runtime.hpp"

#include <malloc.h>

#include <string>
#include <spdlog/spdlog.h>
#include <torch/torch.h>

#include "pls4d/model/blas_kernels.hpp"

namespace pls4d::model {

void configureRuntime(int threads) {
  // glibc mmaps (and unmaps on free) every block over the mmap threshold; tensors of tens of MB
  // then page-fault on every use. Keep freed memory in the heap instead.
  mallopt(M_MMAP_MAX, 0);
  mallopt(M_TRIM_THRESHOLD, -1);
  mallopt(M_TOP_PAD, 256 << 20);
  if (threads > 0) {
    torch::set_num_threads(threads);
  }
  const std::string core = loadedBlasCore();
  spdlog::debug("model runtime: {} torch threads, BLAS {}", torch::get_num_threads(),
                core.empty() ? std::string("(not OpenBLAS)") : "OpenBLAS " + core + " kernels");
}

}  // namespace pls4d::model
