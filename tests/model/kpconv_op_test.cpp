#include <gtest/gtest.h>
#include <torch/torch.h>

#include <string>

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

Problem makeProblem(int64_t m, int64_t n, int64_t h, int64_t cin, int64_t cout, torch::Dtype dtype, uint64_t seed,
                    int64_t kernel_points = 15) {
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
  const auto kp = rigidKernelPoints(static_cast<int>(kernel_points), 0.25f, seed);
  p.kernel = torch::empty({kernel_points, 3}, opts);
  for (int64_t k = 0; k < kernel_points; ++k) {
    for (int64_t a = 0; a < 3; ++a) p.kernel[k][a] = kp[static_cast<std::size_t>(k)][a];
  }
  p.weights = torch::randn({kernel_points, cin, cout}, opts);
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

// Forward and both gradients of the fused operator against the naive one.
void expectFusedMatchesNaive(const Problem& p, bool weights_need_grad) {
  const auto grad_out = torch::randn({p.query.size(0), p.weights.size(2)}, p.features.options());
  torch::Tensor out[2], gf[2], gw[2];
  for (int fused = 0; fused < 2; ++fused) {
    const auto f = p.features.clone().requires_grad_(true);
    const auto w = p.weights.clone().requires_grad_(weights_need_grad);
    out[fused] = run(fused == 1, p, f, w);
    out[fused].backward(grad_out);
    gf[fused] = f.grad();
    gw[fused] = w.grad();
  }
  EXPECT_TRUE(torch::allclose(out[1], out[0], 1e-4, 1e-4)) << (out[1] - out[0]).abs().max();
  EXPECT_TRUE(torch::allclose(gf[1], gf[0], 1e-4, 1e-4)) << (gf[1] - gf[0]).abs().max();
  ASSERT_EQ(gw[1].defined(), weights_need_grad);
  if (weights_need_grad) {
    EXPECT_TRUE(torch::allclose(gw[1], gw[0], 1e-3, 1e-4)) << (gw[1] - gw[0]).abs().max();
  }
}

TEST(KPConvOpTest, RunsItsLoopsOnAllThreads) {
  // The model library must be built with OpenMP, or at::parallel_for runs on one thread.
  torch::set_num_threads(2);
  EXPECT_EQ(fusedLoopThreads(), 2);
  torch::set_num_threads(1);
  EXPECT_EQ(fusedLoopThreads(), 1);
  torch::set_num_threads(2);
}

TEST(KPConvOpTest, MatchesNaiveOverManyBlocksOfWideRows) {
  torch::set_num_threads(2);
  // K * Cin = 600: a 512 KB block holds 109 queries, so 8000 queries take 74 blocks over two
  // threads; 40 channels = two full vectors and a masked tail of 8.
  const auto p = makeProblem(8000, 3000, 10, 40, 6, torch::kFloat, 5);
  expectFusedMatchesNaive(p, true);
  expectFusedMatchesNaive(p, false);  // no weight gradient: no forward buffer kept
}

TEST(KPConvOpTest, MatchesNaiveForKernelSizesOnBothSidesOfTheVectorLanes) {
  // Up to 16 kernel points fill the AVX-512 lanes (where the CPU has them); 17 take the scalar
  // path; an odd channel count leaves a remainder in the channel loops.
  for (const int64_t k : {1, 7, 16, 17}) {
    SCOPED_TRACE("kernel points " + std::to_string(k));
    expectFusedMatchesNaive(makeProblem(400, 250, 12, 3, 5, torch::kFloat, 6, k), true);
  }
  // Channel counts around the 16-lane vectors: exactly one, one and a tail of 1.
  for (const int64_t cin : {16, 17}) {
    SCOPED_TRACE("channels " + std::to_string(cin));
    expectFusedMatchesNaive(makeProblem(300, 200, 12, cin, 5, torch::kFloat, 7), true);
  }
}

// The bottleneck widths (4 and 8 inputs) gather their rows in registers (where the CPU has
// AVX-512), and their inference with up to 8 outputs multiplies the row there too: forward and
// both gradients as the naive operator's, for kernel sizes that fill part of a register, all of
// the registers and one lane short of them, and output counts on both sides of the limit.
TEST(KPConvOpTest, BottleneckRowsGatheredInRegistersMatchNaive) {
  torch::set_num_threads(2);
  for (const int64_t cin : {4, 8}) {
    for (const int64_t k : {1, 3, 7, 15, 16}) {
      for (const int64_t cout : {1, 4, 8, 9}) {
        SCOPED_TRACE("channels " + std::to_string(cin) + " -> " + std::to_string(cout) + ", kernel points " +
                     std::to_string(k));
        const auto p = makeProblem(700, 500, 16, cin, cout, torch::kFloat, 13, k);
        expectFusedMatchesNaive(p, true);
        torch::InferenceMode guard;
        const auto inferred = run(true, p, p.features, p.weights);
        const auto naive = run(false, p, p.features, p.weights);
        EXPECT_GT(naive.abs().max().item<float>(), 0.1f);
        EXPECT_TRUE(torch::allclose(inferred, naive, 1e-4, 1e-4)) << (inferred - naive).abs().max();
        EXPECT_EQ(inferred[699].abs().max().item<float>(), 0.0f);  // no neighbour: zero output
      }
    }
  }
}

// Inference of layers with few inputs and 16-64 outputs multiplies in registers (where the CPU has
// AVX-512) instead of gathering rows: the same outputs as the naive operator and as the gathering
// path (which a weight gradient selects), for output counts that fill 1-4 registers and leave
// tails, input counts of both register paths (up to 4: the row padded to 4 inputs; 5-8: a
// product per hit), and 16 kernel points (the lanes' limit).
TEST(KPConvOpTest, NarrowLayersInferredInRegistersMatchNaive) {
  torch::set_num_threads(2);
  for (const int64_t cin : {1, 3, 4, 7, 8}) {
    for (const int64_t cout : {16, 20, 33, 64}) {
      SCOPED_TRACE("channels " + std::to_string(cin) + " -> " + std::to_string(cout));
      const auto p = makeProblem(900, 600, 16, cin, cout, torch::kFloat, 11, cin == 8 ? 16 : 15);
      torch::Tensor inferred;
      {
        torch::InferenceMode guard;
        inferred = run(true, p, p.features, p.weights);
      }
      const auto naive = run(false, p, p.features, p.weights);
      const auto gathered = run(true, p, p.features, p.weights.clone().requires_grad_(true)).detach();
      EXPECT_GT(naive.abs().max().item<float>(), 0.1f);
      EXPECT_TRUE(torch::allclose(inferred, naive, 1e-4, 1e-4)) << (inferred - naive).abs().max();
      EXPECT_TRUE(torch::allclose(inferred, gathered, 1e-4, 1e-4)) << (inferred - gathered).abs().max();
      EXPECT_EQ(inferred[899].abs().max().item<float>(), 0.0f);  // no neighbour: zero output
    }
  }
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
