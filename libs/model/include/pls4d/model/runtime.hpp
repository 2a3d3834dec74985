#pragma once

namespace pls4d::model {

// Call once, first thing, in any process that runs tensors (inference, training, benches):
// sets glibc malloc so large tensors are not mmapped/unmapped on every allocation
// (M_MMAP_MAX 0, M_TRIM_THRESHOLD -1, M_TOP_PAD 256 MB; page faults dominate otherwise) and
// sets the torch/BLAS thread count (threads <= 0 keeps torch's default).
void configureRuntime(int threads);

}  // namespace pls4d::model
