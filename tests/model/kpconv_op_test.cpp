#include <gtest/gtest.h>
#include <torch/torch.h>

#include "pls4d/core/error.hpp"
#include "pls4d/model/kernel_points.hpp"
#include "pls4d/model/kpconv_op.hpp"

namespace pls4d::model {
namespace {

// A random KPConv problem: points in a 1 m cube, random neighbour lists with shadow entries, the
// last query without any neighbour.
struct Problem {
  torch::Tensor query, support, neighbors, features, kernel, weights;
  double extent = 0.3;
};

Problem makeProblem(int64_t m, int64_t n, int64_t h, int64_t cin, int64_t cout, torch::Dtype dtype, uint64_t seed) {
  torch::manual_seed(seed);
  const auto opts = torch::TensorOptions().dtype(dtype);
  Problem p;
  p.support = torch::rand({n, 3}, opts);
  p.query = torch::rand({m, 3}, opts);
  p.neighbors = torch::randint(0, n, {m, h}, torch::kLong);
  const auto shadow = torch::rand({m, h}) < 0.3;
  p.neighbors.masked_fill_(shadow, n);
  p.neighbors[m - 1].fill_(n);
  p.features = torch::randn({n, cin}, opts);
  const auto kp = rigidKernelPoints(15, 0.25f, seed);
  p.kernel = torch::empty({15, 3}, opts);
  for (int64_t k = 0; k < 15; ++k) {
    for (int64_t a = 0; a < 3; ++a) p.kernel[k][a] = kp[static_cast<std::size_t>(k)][a];
  }
  p.weights = torch::randn({15, cin, cout}, opts);
  return p;
}

torch::Tensor run(bool fused, const Problem& p, const torch::Tensor& f, const torch::Tensor& w) {
  return fused ? kpconv(p.query, p.support, p.neighbors, f, p.kernel, w, p.extent)
               : kpconvNaive(p.query, p.support, p.neighbors, f, p.kernel, w, p.extent);
}

TEST(KPConvOpTest, FusedForwardEqualsNaive) {
  const auto p = makeProblem(300, 200, 12, 8, 5, torch::kFloat, 1);
  const auto fused = run(true, p, p.features, p.weights);
  const auto naive = run(false, p, p.features, p.weights);
  ASSERT_EQ(fused.sizes(), naive.sizes());
  EXPECT_GT(naive.abs().max().item<float>(), 0.1f);  // the problem is not trivially zero
  EXPECT_TRUE(torch::allclose(fused, naive, 1e-4, 1e-4)) << (fused - naive).abs().max();
  EXPECT_EQ(fused[299].abs().max().item<float>(), 0.0f);  // no neighbour: zero output
}

TEST(KPConvOpTest, FusedGradientsEqualNaive) {
  const auto p = makeProblem(500, 300, 16, 6, 7, torch::kFloat, 2);
  const auto grad_out = torch::randn({500, 7});
  torch::Tensor grads[2][2];
  for (int fused = 0; fused < 2; ++fused) {
    const auto f = p.features.clone().requires_grad_(true);
    const auto w = p.weights.clone().requires_grad_(true);
    run(fused == 1, p, f, w).backward(grad_out);
    grads[fused][0] = f.grad();
    grads[fused][1] = w.grad();
  }
  EXPECT_TRUE(torch::allclose(grads[1][0], grads[0][0], 1e-4, 1e-4)) << (grads[1][0] - grads[0][0]).abs().max();
  EXPECT_TRUE(torch::allclose(grads[1][1], grads[0][1], 1e-4, 1e-4)) << (grads[1][1] - grads[0][1]).abs().max();
}

TEST(KPConvOpTest, MatchesNaiveWhenQueriesSpanManyBlocksAndThreads) {
  torch::set_num_threads(2);
  const auto p = makeProblem(1000, 700, 20, 4, 3, torch::kFloat, 3);
  const auto grad_out = torch::randn({1000, 3});
  const auto f = p.features.clone().requires_grad_(true);
  const auto fused = run(true, p, f, p.weights);
  fused.backward(grad_out);
  const auto f2 = p.features.clone().requires_grad_(true);
  const auto naive = run(false, p, f2, p.weights);
  naive.backward(grad_out);
  EXPECT_TRUE(torch::allclose(fused, naive, 1e-4, 1e-4));
  EXPECT_TRUE(torch::allclose(f.grad(), f2.grad(), 1e-4, 1e-4));
}

TEST(KPConvOpTest, PassesFiniteDifferenceCheckInDouble) {
  const auto p = makeProblem(6, 8, 5, 2, 2, torch::kDouble, 4);
  // Put queries on support points so that influences are non-zero.
  const auto q = p.support.narrow(0, 0, 6).clone();
  auto f = p.features.clone();
  auto w = p.weights.clone();
  auto loss = [&](const torch::Tensor& ff, const torch::Tensor& ww) {
    return (kpconv(q, p.support, p.neighbors, ff, p.kernel, ww, p.extent) * torch::arange(12, torch::kDouble).view({6, 2}))
        .sum();
  };
  const auto fv = f.clone().requires_grad_(true);
  const auto wv = w.clone().requires_grad_(true);
  loss(fv, wv).backward();
  const double eps = 1e-6;
  torch::NoGradGuard no_grad;
  auto flat_f = f.view({-1});
  for (int64_t i = 0; i < flat_f.numel(); ++i) {
    const double keep = flat_f[i].item<double>();
    flat_f[i] = keep + eps;
    const double up = loss(f, w).item<double>();
    flat_f[i] = keep - eps;
    const double down = loss(f, w).item<double>();
    flat_f[i] = keep;
    EXPECT_NEAR((up - down) / (2 * eps), fv.grad().view({-1})[i].item<double>(), 1e-6);
  }
  auto flat_w = w.view({-1});
  for (int64_t i = 0; i < flat_w.numel(); ++i) {
    const double keep = flat_w[i].item<double>();
    flat_w[i] = keep + eps;
    const double up = loss(f, w).item<double>();
    flat_w[i] = keep - eps;
    const double down = loss(f, w).item<double>();
    flat_w[i] = keep;
    EXPECT_NEAR((up - down) / (2 * eps), wv.grad().view({-1})[i].item<double>(), 1e-6);
  }
  EXPECT_GT(wv.grad().abs().sum().item<double>(), 0.0);
}

TEST(KPConvOpTest, RejectsMalformedInputs) {
  const auto p = makeProblem(10, 10, 4, 3, 2, torch::kFloat, 5);
  auto call = [&](const torch::Tensor& q, const torch::Tensor& s, const torch::Tensor& nb, const torch::Tensor& f,
                  const torch::Tensor& kp, const torch::Tensor& w, double extent) {
    return kpconv(q, s, nb, f, kp, w, extent);
  };
  EXPECT_THROW(call(p.query.narrow(1, 0, 2), p.support, p.neighbors, p.features, p.kernel, p.weights, 0.3), Error);
  EXPECT_THROW(call(p.query, p.support, p.neighbors.narrow(0, 0, 5), p.features, p.kernel, p.weights, 0.3), Error);
  EXPECT_THROW(call(p.query, p.support, p.neighbors.to(torch::kInt), p.features, p.kernel, p.weights, 0.3), Error);
  EXPECT_THROW(call(p.query, p.support, p.neighbors + 1, p.features, p.kernel, p.weights, 0.3), Error);  // > N
  EXPECT_THROW(call(p.query, p.support, p.neighbors - 100, p.features, p.kernel, p.weights, 0.3), Error);
  EXPECT_THROW(call(p.query, p.support, p.neighbors, p.features.narrow(0, 0, 9), p.kernel, p.weights, 0.3), Error);
  EXPECT_THROW(call(p.query, p.support, p.neighbors, p.features, p.kernel, p.weights.narrow(1, 0, 2), 0.3), Error);
  EXPECT_THROW(call(p.query, p.support, p.neighbors, p.features, p.kernel, p.weights.to(torch::kDouble), 0.3), Error);
  EXPECT_THROW(call(p.query, p.support, p.neighbors, p.features, p.kernel, p.weights, 0.0), Error);
  EXPECT_THROW(kpconvNaive(p.query, p.support, p.neighbors, p.features, p.kernel, p.weights, -1.0), Error);
}

}  // namespace
}  // namespace pls4d::model
