#include <chrono>
#include <cstdio>
#include <set>

#include <gtest/gtest.h>

#include "network_test_util.hpp"
#include "pls4d/model/runtime.hpp"

namespace pls4d::model {
namespace {

// Mean IoU over the classes present in the ground truth.
double meanIou(const torch::Tensor& pred, const torch::Tensor& gt) {
  std::set<int64_t> classes;
  const auto g = gt.accessor<int64_t, 1>();
  for (int64_t i = 0; i < g.size(0); ++i) classes.insert(g[i]);
  double sum = 0;
  for (const auto c : classes) {
    const auto p = pred == c, t = gt == c;
    sum += (p & t).sum().item<double>() / (p | t).sum().item<double>();
  }
  return sum / static_cast<double>(classes.size());
}

TEST(NetworkOverfitTest, TinyModelOverfitsOneSyntheticVolume) {
  // One thread: OpenMP workers spin-wait, which on a shared, loaded machine costs more than it gains.
  configureRuntime(1);
  torch::manual_seed(21);
  const auto a = testing::tinyArchitecture();
  const auto s = testing::makeSyntheticScene(22, 0.3f, 6.0f);
  const auto st = testing::sceneTensors(s, a);
  PanopticNet net(a);
  torch::optim::Adam opt(net->parameters(), torch::optim::AdamOptions(2e-2));
  const LossOptions lo;
  constexpr int kIterations = 80;
  float first_ce = 0, last_ce = 0;
  const auto start = std::chrono::steady_clock::now();
  for (int it = 0; it < kIterations; ++it) {
    opt.zero_grad();
    const auto out = net->forward(st.pyramid, st.features);
    const auto l = computeLosses(out, st.targets, lo, it < kIterations / 3, static_cast<std::uint64_t>(it));
    l.total.backward();
    opt.step();
    if (it == 0) first_ce = l.cross_entropy.item<float>();
    last_ce = l.cross_entropy.item<float>();
    if (it % 20 == 0) std::printf("iteration %d: CE %.4f, total %.4f\n", it, last_ce, l.total.item<float>());
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  net->eval();
  torch::NoGradGuard no_grad;
  const auto out = net->forward(st.pyramid, st.features);
  const auto pred = out.semantic_logits.argmax(1) + 1;
  const double miou = meanIou(pred, st.targets.labels);
  RecordProperty("iterations_per_second", std::to_string(kIterations / seconds));
  EXPECT_LT(last_ce, 0.2f * first_ce);
  EXPECT_GT(miou, 0.9) << "points " << s.size() << ", CE " << first_ce << " -> " << last_ce;
  // Objectness is learnt too: higher on cars than on the road.
  const auto car = st.targets.labels == 1;
  EXPECT_GT(out.objectness.index({car}).mean().item<float>(), out.objectness.index({~car}).mean().item<float>());
}

}  // namespace
}  // namespace pls4d::model
