#pragma once
#include <torch/torch.h>

namespace pls4d::model {

// Rigid KPConv (Thomas et al., ICCV 2019): linear influence max(0, 1 - |y - x_k| / extent), sum aggregation.
// query [M,3] f32, support [N,3] f32, neighbors [M,H] int64 (index N = no neighbour, "shadow"),
// features [N,Cin] f32, kernel_points [K,3] f32 (relative to the query point), weights [K,Cin,Cout] f32.
// Returns [M,Cout]. Differentiable w.r.t. features and weights.
torch::Tensor kpconv(const torch::Tensor& query, const torch::Tensor& support, const torch::Tensor& neighbors,
                     const torch::Tensor& features, const torch::Tensor& kernel_points, const torch::Tensor& weights,
                     double extent);  // fused

// The gather formulation (materialises M x H x K x Cin), for tests and the benchmark; also the
// path taken for CUDA tensors.
torch::Tensor kpconvNaive(const torch::Tensor& query, const torch::Tensor& support, const torch::Tensor& neighbors,
                          const torch::Tensor& features, const torch::Tensor& kernel_points,
                          const torch::Tensor& weights, double extent);

// Threads that the fused operator's loops run on: at::get_num_threads() when the library is
// built with OpenMP, 1 when not (at::parallel_for is a header around "#pragma omp parallel").
int fusedLoopThreads();

}  // namespace pls4d::model
