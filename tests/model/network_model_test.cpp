#include <algorithm>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "network_test_util.hpp"
#include "pls4d/core/error.hpp"
#include "pls4d/model/blocks.hpp"
#include "pls4d/model/checkpoint.hpp"
#include "pls4d/model/inference.hpp"
#include "pls4d/model/losses.hpp"
#include "pls4d/testing/test_paths.hpp"

namespace pls4d::model {
namespace {

// Threads and device, the input subsampled by the network, no class bias.
InferenceOptions inferenceOptions(int threads, const std::string& device) {
  InferenceOptions o;
  o.threads = threads;
  o.device = device;
  o.subsample_input = true;
  return o;
}

using testing::makeSyntheticScene;
using testing::sceneTensors;
using testing::tinyArchitecture;

bool sameState(torch::nn::Module& a, torch::nn::Module& b) {
  const auto pa = a.named_parameters(), pb = b.named_parameters();
  const auto ba = a.named_buffers(), bb = b.named_buffers();
  if (pa.size() != pb.size() || ba.size() != bb.size()) return false;
  for (const auto& p : pa)
    if (!torch::equal(p.value(), pb[p.key()])) return false;
  for (const auto& p : ba)
    if (!torch::equal(p.value(), bb[p.key()])) return false;
  return true;
}

TEST(BlocksTest, MaxPoolTakesTheMaximumOverNeighboursAndIgnoresShadows) {
  torch::manual_seed(1);
  const auto x = torch::randn({5, 3});
  const auto nb = torch::tensor({0, 2, 5, 1, 5, 5}, torch::kLong).reshape({2, 3});  // 5 = shadow
  const auto y = maxPool(x, nb);
  EXPECT_TRUE(torch::allclose(y[0], torch::max(x[0], x[2]).clamp_min(0)));  // the shadow row is zero
  EXPECT_TRUE(torch::allclose(y[1], x[1].clamp_min(0)));
  // Inference takes the values alone (amax): the same values as with gradients.
  torch::InferenceMode guard;
  EXPECT_TRUE(torch::equal(maxPool(x, nb), y.detach()));
}

// Inference's gather-free max pooling against the gather and max of training, on a level-sized
// random case with padded rows, a row of padding alone, and negative values everywhere.
TEST(BlocksTest, InferenceMaxPoolEqualsTheGatheredMaximum) {
  torch::manual_seed(7);
  const int64_t n = 300, m = 120, h = 16, c = 24;
  const auto x = torch::randn({n, c}) - 0.5;
  auto nb = torch::randint(0, n + 1, {m, h}, torch::kLong);  // n = padding, now and then
  nb[5].fill_(n);
  const auto reference = maxPool(x, nb);  // with gradients on: gather, then max
  torch::InferenceMode guard;
  const auto fast = maxPool(x, nb);
  EXPECT_TRUE(torch::equal(fast, reference));
  EXPECT_TRUE(torch::equal(fast[5], torch::zeros({c})));
  auto bad = nb.clone();
  bad[3][2] = n + 1;
  EXPECT_THROW(maxPool(x, bad), Error);
}

TEST(BlocksTest, NearestUpsampleCopiesTheCoarseRow) {
  const auto x = torch::randn({3, 4});
  const auto up = torch::tensor({2, 0, 0, 1}, torch::kLong);
  const auto y = nearestUpsample(x, up);
  ASSERT_EQ(y.size(0), 4);
  EXPECT_TRUE(torch::equal(y[0], x[2]));
  EXPECT_TRUE(torch::equal(y[2], x[0]));
  // A padding index (the row count) still reads the zero shadow row.
  const auto padded = nearestUpsample(x, torch::tensor({1, 3}, torch::kLong));
  EXPECT_TRUE(torch::equal(padded[0], x[1]));
  EXPECT_TRUE(torch::equal(padded[1], torch::zeros({4})));
}

TEST(BlocksTest, StridedResnetbGivesOneRowPerCoarsePoint) {
  const auto s = makeSyntheticScene(3);
  const auto a = tinyArchitecture();
  const auto st = sceneTensors(s, a);
  ResnetBottleneck block(8, 16, true, a.kernel_points, a.radius(0), a.extent(0), BlockOptions{});
  const auto y = block(BlockGeometry{st.pyramid.points[1], st.pyramid.points[0], st.pyramid.pools[0]},
                       torch::randn({st.pyramid.points[0].size(0), 8}));
  EXPECT_EQ(y.size(0), st.pyramid.points[1].size(0));
  EXPECT_EQ(y.size(1), 16);
}

TEST(NetworkTest, EveryShippedArchitectureBuilds) {
  for (const auto& entry : std::filesystem::directory_iterator(configPath("model"))) {
    if (entry.path().extension() != ".yaml") continue;
    PanopticNet net(loadArchitecture(entry.path().string()));
    EXPECT_GT(net->parameters().size(), 10u) << entry.path();
  }
}

TEST(NetworkTest, HeadsGiveOneRowPerPointWithTheirRanges) {
  const auto s = makeSyntheticScene(4);
  for (const auto& name : {"tiny_test", "cpu_small"}) {
    const auto a = loadShippedArchitecture(name);
    const auto st = sceneTensors(s, a);
    PanopticNet net(a);
    const auto out = net->forward(st.pyramid, st.features);
    const auto n = static_cast<int64_t>(s.size());
    EXPECT_EQ(out.semantic_logits.sizes(), (std::vector<int64_t>{n, 19})) << name;
    EXPECT_EQ(out.embedding.sizes(), (std::vector<int64_t>{n, a.embedding_dim}));
    EXPECT_EQ(out.variance.sizes(), (std::vector<int64_t>{n, a.embedding_dim + 4}));
    EXPECT_GT(out.objectness.min().item<float>(), 0.0f);
    EXPECT_LT(out.objectness.max().item<float>(), 1.0f);
    EXPECT_GE(out.variance.min().item<float>(), static_cast<float>(a.variance_epsilon) * 0.999f);
  }
}

// Inference folds every BatchNorm into the weights before it: the outputs stay those of the
// eval network (up to float rounding), for trained-like statistics far from the identity.
TEST(NetworkTest, FoldedBatchNormGivesTheEvalNetworksOutputs) {
  const auto s = makeSyntheticScene(6);
  for (const auto& name : {"tiny_test", "cpu_small"}) {
    const auto a = loadShippedArchitecture(name);
    const auto st = sceneTensors(s, a);
    torch::manual_seed(21);
    PanopticNet plain(a), folded(a);
    {
      torch::NoGradGuard no_grad;
      for (auto& b : plain->named_buffers()) {
        if (b.key().find("running_mean") != std::string::npos) b.value().normal_(0.0, 0.5);
        if (b.key().find("running_var") != std::string::npos) b.value().uniform_(0.3, 3.0);
      }
      for (auto& p : plain->named_parameters()) {
        if (p.key().find(".bn.") != std::string::npos) p.value().uniform_(-1.5, 1.5);
      }
      const auto from = plain->named_parameters();
      for (auto& p : folded->named_parameters()) p.value().copy_(from[p.key()]);
      const auto buffers = plain->named_buffers();
      for (auto& b : folded->named_buffers()) b.value().copy_(buffers[b.key()]);
    }
    plain->eval();
    folded->eval();
    folded->foldBatchNorm();
    EXPECT_TRUE(folded->folded());
    torch::InferenceMode guard;
    const auto x = plain->forward(st.pyramid, st.features);
    const auto y = folded->forward(st.pyramid, st.features);
    const auto close = [](const torch::Tensor& u, const torch::Tensor& v) {
      return (u - v).abs().max().item<float>() <= 1e-4f * std::max(1.0f, u.abs().max().item<float>());
    };
    EXPECT_TRUE(close(x.semantic_logits, y.semantic_logits)) << name;
    EXPECT_TRUE(close(x.objectness, y.objectness)) << name;
    EXPECT_TRUE(close(x.embedding, y.embedding)) << name;
    EXPECT_TRUE(close(x.variance, y.variance)) << name;
    EXPECT_GT(x.semantic_logits.abs().max().item<float>(), 0.1f);  // not a trivially zero output
  }
}

TEST(NetworkTest, ForwardRejectsFeaturesOfTheWrongShape) {
  const auto s = makeSyntheticScene(5);
  const auto a = tinyArchitecture();
  const auto st = sceneTensors(s, a);
  PanopticNet net(a);
  EXPECT_THROW(net->forward(st.pyramid, torch::ones({3, 2})), Error);
}

TEST(LossesTest, CrossEntropyIgnoresClassZero) {
  torch::manual_seed(2);
  const auto logits = torch::randn({6, 19});
  const auto labels = torch::tensor({0, 3, 0, 9, 19, 1}, torch::kLong);
  auto changed = logits.clone();
  changed[0] = torch::randn({19});
  changed[2] = torch::randn({19});
  EXPECT_FLOAT_EQ(semanticLoss(logits, labels).item<float>(), semanticLoss(changed, labels).item<float>());
  const auto keep = torch::tensor({1, 3, 4, 5}, torch::kLong);
  const auto expected = torch::nn::functional::cross_entropy(logits.index_select(0, keep), labels.index_select(0, keep) - 1);
  EXPECT_NEAR(semanticLoss(logits, labels).item<float>(), expected.item<float>(), 1e-5);
}

TEST(LossesTest, ClassWeightsMakeTheWeightedMeanOverLabelledPoints) {
  torch::manual_seed(3);
  const auto logits = torch::randn({5, 19});
  const auto labels = torch::tensor({0, 3, 3, 9, 19}, torch::kLong);
  std::vector<double> w(20, 1.0);
  w[3] = 4.0;
  w[9] = 0.0;  // class 9's point no longer counts
  const auto per_point = torch::nn::functional::cross_entropy(
      logits, labels - 1,
      torch::nn::functional::CrossEntropyFuncOptions().ignore_index(-1).reduction(torch::kNone));
  const float expected = (4 * per_point[1].item<float>() + 4 * per_point[2].item<float>() + per_point[4].item<float>()) / 9;
  EXPECT_NEAR(semanticLoss(logits, labels, w).item<float>(), expected, 1e-5);
  // All-ones weights are the unweighted loss.
  EXPECT_NEAR(semanticLoss(logits, labels, std::vector<double>(20, 1.0)).item<float>(),
              semanticLoss(logits, labels).item<float>(), 1e-6);
  EXPECT_THROW(semanticLoss(logits, labels, std::vector<double>(19, 1.0)), std::invalid_argument);
}

TEST(LossesTest, ObjectnessWeighsPositiveTargetsAHundredTimes) {
  const auto target = torch::tensor({0.0f, 0.5f});
  const auto pred = torch::tensor({0.2f, 0.3f});
  const float expected = (1.0f * 0.04f + 100.0f * 0.04f) / 2.0f;
  EXPECT_NEAR(objectnessLoss(pred, target, 100.0).item<float>(), expected, 1e-5);
}

TEST(LossesTest, MembershipIsOneAtTheMeanAndFallsWithMahalanobisDistance) {
  const auto mean = torch::tensor({1.0f, 2.0f});
  const auto var = torch::tensor({0.25f, 4.0f});
  const auto pts = torch::tensor({1.0f, 2.0f, 1.5f, 2.0f, 1.0f, 4.0f, 3.0f, 2.0f}).reshape({4, 2});
  const auto p = membership(pts, mean, var);
  EXPECT_FLOAT_EQ(p[0].item<float>(), 1.0f);
  EXPECT_NEAR(p[1].item<float>(), std::exp(-0.5f), 1e-6);  // one sigma along x
  EXPECT_NEAR(p[2].item<float>(), std::exp(-0.5f), 1e-6);  // one sigma along y
  EXPECT_LT(p[3].item<float>(), p[1].item<float>());
}

TEST(LossesTest, InstanceLossIsSmallerForSeparatedEmbeddings) {
  const auto s = makeSyntheticScene(6);
  const auto st = sceneTensors(s, tinyArchitecture());
  const auto n = static_cast<int64_t>(s.size());
  NetworkTensors good, bad;
  // Separated: each instance at its own embedding, tight variance; otherwise all at zero.
  good.embedding = torch::nn::functional::one_hot(st.targets.instances, 4).to(torch::kFloat) * 10.0f;
  good.variance = torch::full({n, 8}, 1.0f);
  good.variance.slice(1, 4, 8).fill_(100.0f);  // space and time hardly matter
  bad.embedding = torch::zeros({n, 4});
  bad.variance = good.variance;
  const float lg = instanceLoss(good, st.targets, 0.9, 7).item<float>();
  const float lb = instanceLoss(bad, st.targets, 0.9, 7).item<float>();
  EXPECT_LT(lg, 0.5f * lb);
}

TEST(LossesTest, VarianceLossIsZeroOnlyForConstantVariancePerInstance) {
  const auto instances = torch::tensor({0, 1, 1, 2, 2}, torch::kLong);
  auto v = torch::tensor({9.0f, 1.0f, 1.0f, 3.0f, 3.0f}).reshape({5, 1});
  EXPECT_FLOAT_EQ(varianceLoss(v, instances).item<float>(), 0.0f);
  v[1][0] = 2.0f;
  EXPECT_GT(varianceLoss(v, instances).item<float>(), 0.0f);
}

TEST(LossesTest, PretrainingTrainsOnlyCrossEntropyAndObjectness) {
  const auto s = makeSyntheticScene(8);
  const auto a = tinyArchitecture();
  const auto st = sceneTensors(s, a);
  PanopticNet net(a);
  const auto out = net->forward(st.pyramid, st.features);
  const LossOptions o;
  const auto pre = computeLosses(out, st.targets, o, true, 1);
  EXPECT_NEAR(pre.total.item<float>(), (pre.cross_entropy + pre.objectness).item<float>(), 1e-5);
  const auto full = computeLosses(out, st.targets, o, false, 1);
  EXPECT_GT(full.instance.item<float>(), 0.0f);
  EXPECT_NEAR(full.total.item<float>(),
              (full.cross_entropy + full.objectness + 0.1 * full.instance + 0.01 * full.variance).item<float>(), 1e-4);
}

class CheckpointTest : public ::testing::Test {
 protected:
  pls4d::testing::TempDir dir_{"pls4d-network"};
  std::string path(const std::string& name) const { return (dir_.path() / name).string(); }
};

// A folded network's weights are not the trained ones: it is not saved, and only an eval
// network folds.
TEST_F(CheckpointTest, AFoldedNetworkIsNotSavedAndATrainingOneDoesNotFold) {
  PanopticNet net(tinyArchitecture());
  EXPECT_THROW(net->foldBatchNorm(), Error);  // training mode
  net->eval();
  net->foldBatchNorm();
  EXPECT_THROW(saveCheckpoint(path("folded.pt"), net), Error);
  EXPECT_FALSE(std::filesystem::exists(path("folded.pt")));
}

TEST_F(CheckpointTest, RoundTripIsExact) {
  const auto a = tinyArchitecture();
  torch::manual_seed(11);
  PanopticNet net(a);
  const auto s = makeSyntheticScene(9);
  const auto st = sceneTensors(s, a);
  net->forward(st.pyramid, st.features);  // moves the BatchNorm running statistics
  saveCheckpoint(path("a.pt"), net, "{\"iteration\": 3}");
  CheckpointInfo info;
  auto loaded = loadCheckpoint(path("a.pt"), &info);
  EXPECT_TRUE(sameState(*net, *loaded));
  EXPECT_EQ(info.metadata, "{\"iteration\": 3}");
  EXPECT_EQ(firstDifference(info.architecture, a), "");
  net->eval();
  loaded->eval();
  EXPECT_TRUE(torch::equal(net->forward(st.pyramid, st.features).semantic_logits,
                           loaded->forward(st.pyramid, st.features).semantic_logits));
}

TEST_F(CheckpointTest, MissingFileIsAnIoErrorNamingIt) {
  try {
    loadCheckpoint(path("none.pt"));
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kIo);
    EXPECT_EQ(e.where(), path("none.pt"));
  }
}

TEST_F(CheckpointTest, ForeignFileIsRejected) {
  std::ofstream(path("junk.pt")) << "not a checkpoint";
  try {
    loadCheckpoint(path("junk.pt"));
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kModel);
  }
}

TEST_F(CheckpointTest, ConfigMismatchNamesTheField) {
  const auto a = tinyArchitecture();
  PanopticNet net(a);
  saveCheckpoint(path("a.pt"), net);
  auto other_yaml = a.yaml_text;
  other_yaml.replace(other_yaml.find("embedding_dim: 4"), 16, "embedding_dim: 6");
  PanopticNet other(parseArchitecture(other_yaml, "other"));
  try {
    loadCheckpointInto(path("a.pt"), other);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kMismatch);
    EXPECT_NE(e.where().find("embedding_dim"), std::string::npos) << e.what();
  }
}

// The tiny architecture with the remission input appended.
Architecture withRemission(const Architecture& a) {
  auto yaml = a.yaml_text;
  const std::string count = "in_features: 2";
  const auto at = yaml.find(count);
  EXPECT_NE(at, std::string::npos);
  yaml.replace(at, count.size(), "inputs: [one, z, remission]");
  return parseArchitecture(yaml, "tiny_test + remission");
}

// Fine-tuning with a new input starts from the old network: its first kernel's new column is 0,
// so the widened network computes what the stored one did, whatever the new input holds.
TEST_F(CheckpointTest, AnAppendedInputStartsAtZeroWeightAndChangesNothing) {
  const auto a = tinyArchitecture();
  torch::manual_seed(21);
  PanopticNet net(a);
  saveCheckpoint(path("a.pt"), net);
  const auto wide_arch = withRemission(a);
  PanopticNet wide(wide_arch);
  EXPECT_THROW(loadCheckpointInto(path("a.pt"), wide), Error);  // only fine-tuning widens
  loadCheckpointInto(path("a.pt"), wide, nullptr, /*fine_tuning=*/true);
  const auto s = makeSyntheticScene(9);
  const auto st = sceneTensors(s, a);
  auto wide_features = torch::cat({st.features, torch::rand({st.features.size(0), 1})}, 1);
  net->eval();
  wide->eval();
  const auto before = net->forward(st.pyramid, st.features);
  const auto after = wide->forward(st.pyramid, wide_features);
  EXPECT_TRUE(torch::allclose(before.semantic_logits, after.semantic_logits, 1e-5, 1e-6));
  EXPECT_TRUE(torch::allclose(before.embedding, after.embedding, 1e-5, 1e-6));
  // A checkpoint with more inputs than the network, or with another architecture, never widens.
  saveCheckpoint(path("wide.pt"), wide);
  PanopticNet narrow(a);
  EXPECT_THROW(loadCheckpointInto(path("wide.pt"), narrow, nullptr, true), Error);
}

// Fine-tuning on another level-0 grid: every length in the network is a multiple of its level's
// grid, so the checkpoint on grid g, loaded into a network on grid 2g, computes on the scene
// scaled by 2 what it computed on the scene itself (a power of two keeps the voxels and the
// neighbourhoods exact). Only fine-tuning regrids.
TEST_F(CheckpointTest, AnotherFirstGridRescalesTheKernelPointsAndKeepsTheWeights) {
  const auto a = tinyArchitecture();
  auto yaml = a.yaml_text;
  const std::string grid = "first_grid: 0.25";
  const auto at = yaml.find(grid);
  ASSERT_NE(at, std::string::npos);
  yaml.replace(at, grid.size(), "first_grid: 0.5");
  const auto coarse_arch = parseArchitecture(yaml, "tiny_test on 0.5 m");
  torch::manual_seed(23);
  PanopticNet net(a);
  saveCheckpoint(path("a.pt"), net);
  PanopticNet coarse(coarse_arch);
  EXPECT_THROW(loadCheckpointInto(path("a.pt"), coarse), Error);
  loadCheckpointInto(path("a.pt"), coarse, nullptr, /*fine_tuning=*/true);

  const auto s = makeSyntheticScene(9);
  auto scaled = s;
  for (auto& p : scaled.points) p *= 2.0f;
  const auto st = sceneTensors(s, a);
  const auto scaled_st = sceneTensors(scaled, coarse_arch);
  ASSERT_EQ(st.pyramid.points.size(), scaled_st.pyramid.points.size());
  for (std::size_t l = 0; l < st.pyramid.points.size(); ++l) {
    ASSERT_EQ(st.pyramid.points[l].size(0), scaled_st.pyramid.points[l].size(0)) << "level " << l;
  }
  net->eval();
  coarse->eval();
  const auto before = net->forward(st.pyramid, st.features);
  const auto after = coarse->forward(scaled_st.pyramid, st.features);
  EXPECT_TRUE(torch::allclose(before.semantic_logits, after.semantic_logits, 1e-4, 1e-5));
  EXPECT_TRUE(torch::allclose(before.objectness, after.objectness, 1e-4, 1e-5));
  EXPECT_TRUE(torch::allclose(before.embedding, after.embedding, 1e-4, 1e-5));

  // Another grid and another width at once does not load, and the error names the width.
  auto wide_yaml = yaml;
  wide_yaml.replace(wide_yaml.find("head_features: 16"), 17, "head_features: 24");
  PanopticNet other(parseArchitecture(wide_yaml, "tiny_test on 0.5 m, wider heads"));
  try {
    loadCheckpointInto(path("a.pt"), other, nullptr, true);
    ADD_FAILURE() << "a wider network loaded";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("architecture.head_features"), std::string::npos) << e.what();
  }
}

TEST_F(CheckpointTest, WrongShapeNamesTheParameter) {
  // Parameters of a wider network stored under the tiny network's architecture.
  const auto a = tinyArchitecture();
  auto wide_yaml = a.yaml_text;
  wide_yaml.replace(wide_yaml.find("head_features: 16"), 17, "head_features: 24");
  PanopticNet wide(parseArchitecture(wide_yaml, "wide"));
  c10::Dict<std::string, at::Tensor> tensors;
  for (const auto& p : wide->named_parameters()) tensors.insert(p.key(), p.value().detach());
  for (const auto& b : wide->named_buffers()) tensors.insert(b.key(), b.value());
  c10::impl::GenericDict records(c10::StringType::get(), c10::AnyType::get());
  records.insert(std::string("tag"), std::string("pls4d-checkpoint"));
  records.insert(std::string("format_version"), static_cast<int64_t>(kCheckpointFormatVersion));
  records.insert(std::string("architecture_yaml"), a.yaml_text);
  records.insert(std::string("parameters"), c10::IValue(tensors));
  const auto bytes = torch::pickle_save(c10::IValue(records));
  std::ofstream(path("bad.pt"), std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  try {
    loadCheckpoint(path("bad.pt"));
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kModel);
    EXPECT_NE(e.where().find("_hidden"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("shape"), std::string::npos) << e.what();
  }
}

class InferenceTest : public CheckpointTest {
 protected:
  void SetUp() override {
    torch::manual_seed(12);
    PanopticNet net(tinyArchitecture());
    saveCheckpoint(path("net.pt"), net);
    const auto s = makeSyntheticScene(13);
    for (std::size_t i = 0; i < s.size(); ++i) {
      for (int d = 0; d < 3; ++d) input_.xyzt.push_back(s.points[i][d] + (d == 0 ? 1000.0f : 0.0f));
      input_.xyzt.push_back(s.t[i]);
      input_.sensor_z.push_back(s.sensor_z[i]);
    }
  }
  NetworkInput input_;
};

TEST_F(InferenceTest, GivesEveryInputPointAClassAndItsOutputs) {
  InferenceOptions everywhere = inferenceOptions(1, "cpu");
  everywhere.embedding_heads_on_things = false;
  const auto net = PanopticNetwork::load(path("net.pt"), everywhere);
  const auto out = net.infer(input_);
  const auto n = input_.size();
  ASSERT_EQ(out.size(), n);
  // One embedding and variance row per level-0 voxel, which each point names.
  ASSERT_EQ(out.row.size(), n);
  const std::size_t rows = out.variance.size() / 8;
  EXPECT_EQ(out.variance.size(), rows * 8);
  EXPECT_EQ(out.embedding.size(), rows * 4);
  EXPECT_LT(rows, n);  // the scene has points closer than the first grid
  std::vector<bool> named(rows, false);
  for (std::size_t i = 0; i < n; ++i) {
    ASSERT_LT(out.row[i], rows) << i;
    named[out.row[i]] = true;
  }
  EXPECT_EQ(std::count(named.begin(), named.end(), false), 0);  // every row is some point's
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_GE(out.semantic[i], 1);
    EXPECT_LE(out.semantic[i], 19);
    EXPECT_GT(out.semantic_probability[i], 1.0f / 19.0f - 1e-6f);
  }
}

// By default the embedding and variance heads run on the thing voxels alone: the thing points get
// what the heads on every voxel give them, the others no row; objectness is everyone's.
TEST_F(InferenceTest, EmbeddingHeadsRunOnTheThingVoxelsAlone) {
  InferenceOptions everywhere = inferenceOptions(1, "cpu");
  everywhere.embedding_heads_on_things = false;
  const auto all = PanopticNetwork::load(path("net.pt"), everywhere).infer(input_);
  const auto things = PanopticNetwork::load(path("net.pt"), inferenceOptions(1, "cpu")).infer(input_);
  const std::size_t n = input_.size();
  ASSERT_EQ(things.size(), n);
  ASSERT_EQ(things.row.size(), n);
  EXPECT_EQ(things.semantic, all.semantic);
  EXPECT_EQ(things.semantic_probability, all.semantic_probability);
  EXPECT_EQ(things.objectness, all.objectness);
  const std::size_t rows = things.variance.size() / 8;
  ASSERT_EQ(things.embedding.size(), rows * 4);
  std::vector<bool> named(rows, false);
  std::size_t thing_points = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (things.semantic[i] > 8) {
      EXPECT_EQ(things.row[i], NetworkOutput::kNoRow) << i;
      continue;
    }
    ++thing_points;
    ASSERT_LT(things.row[i], rows) << i;
    named[things.row[i]] = true;
    for (std::size_t d = 0; d < 4; ++d) {
      EXPECT_NEAR(things.embedding[4 * things.row[i] + d], all.embedding[4 * all.row[i] + d], 1e-5f) << i;
    }
    for (std::size_t d = 0; d < 8; ++d) {
      EXPECT_NEAR(things.variance[8 * things.row[i] + d], all.variance[8 * all.row[i] + d], 1e-5f) << i;
    }
  }
  ASSERT_GT(thing_points, 0u);
  ASSERT_LT(thing_points, n);  // both kinds, or the test says nothing
  EXPECT_EQ(std::count(named.begin(), named.end(), false), 0);  // a row for thing voxels alone
  EXPECT_LT(rows, all.variance.size() / 8);
}

// The warm-up pass before the first volume leaves nothing behind that the outputs depend on.
TEST_F(InferenceTest, AWarmUpPassChangesNoOutput) {
  const auto cold = PanopticNetwork::load(path("net.pt"), inferenceOptions(1, "cpu"));
  const auto warm = PanopticNetwork::load(path("net.pt"), inferenceOptions(1, "cpu"));
  warm.warmUp(20000);
  const auto a = cold.infer(input_);
  const auto b = warm.infer(input_);
  EXPECT_EQ(a.semantic, b.semantic);
  EXPECT_EQ(a.objectness, b.objectness);
  EXPECT_EQ(a.embedding, b.embedding);
  EXPECT_EQ(a.row, b.row);
}

TEST_F(InferenceTest, IsDeterministic) {
  const auto net = PanopticNetwork::load(path("net.pt"));
  const auto a = net.infer(input_);
  const auto b = net.infer(input_);
  EXPECT_EQ(a.semantic, b.semantic);
  EXPECT_EQ(a.embedding, b.embedding);
  EXPECT_EQ(a.objectness, b.objectness);
}

// One point far from the rest must leave every other point's outputs as they were: the centre
// of the volume (and so every voxel border) used to move with the far point.
TEST_F(InferenceTest, AFarPointChangesNoOtherPointsOutputs) {
  const auto net = PanopticNetwork::load(path("net.pt"), inferenceOptions(1, "cpu"));
  const auto before = net.infer(input_);
  auto with_far = input_;
  with_far.xyzt.insert(with_far.xyzt.end(), {1000.0f + 600.0f, 3.0f, 0.5f, 0.0f});
  with_far.sensor_z.push_back(0.5f);
  const auto after = net.infer(with_far);
  const std::size_t n = input_.size();
  ASSERT_EQ(after.size(), n + 1);
  std::size_t changed = 0;
  for (std::size_t i = 0; i < n; ++i) changed += before.semantic[i] != after.semantic[i] ? 1 : 0;
  EXPECT_EQ(changed, 0u);
  for (std::size_t i = 0; i < n; ++i) EXPECT_NEAR(before.objectness[i], after.objectness[i], 1e-4f) << i;
}

TEST_F(InferenceTest, RejectsBadInputAndOptions) {
  const auto net = PanopticNetwork::load(path("net.pt"));
  auto bad = input_;
  bad.xyzt.pop_back();
  EXPECT_THROW(net.infer(bad), Error);
  EXPECT_THROW(net.infer(NetworkInput{}), Error);
  bad = input_;
  bad.sensor_z[3] = std::nanf("");
  EXPECT_THROW(net.infer(bad), Error);
  EXPECT_THROW(PanopticNetwork::load(path("net.pt"), inferenceOptions(0, "cpu")), Error);
  EXPECT_THROW(PanopticNetwork::load(path("net.pt"), inferenceOptions(1, "tpu")), Error);
}

// A model that reads remission takes it from the input (a change moves its outputs), and refuses
// an input without it by name; a model of [1, z] alone runs without it.
TEST_F(InferenceTest, AModelThatReadsRemissionRefusesAVolumeWithout) {
  torch::manual_seed(23);
  PanopticNet wide(withRemission(tinyArchitecture()));
  {
    torch::NoGradGuard no_grad;
    for (auto& p : wide->named_parameters())
      if (p.key() == "encoder0.conv.weights") p.value().select(1, 2).normal_(0.0, 1.0);
  }
  saveCheckpoint(path("wide.pt"), wide);
  const auto net = PanopticNetwork::load(path("wide.pt"), inferenceOptions(1, "cpu"));
  try {
    net.infer(input_);
    ADD_FAILURE() << "a volume without remission accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.where(), "NetworkInput.remission") << e.what();
  }
  auto dark = input_, bright = input_;
  dark.remission.assign(input_.size(), 0.05f);
  bright.remission.assign(input_.size(), 0.9f);
  const auto a = net.infer(dark);
  const auto b = net.infer(bright);
  EXPECT_NE(a.objectness, b.objectness);
  bright.remission[7] = std::nanf("");
  EXPECT_THROW(net.infer(bright), Error);
  // cpu_small's inputs: the remission is there or not, the outputs are the same.
  const auto plain = PanopticNetwork::load(path("net.pt"), inferenceOptions(1, "cpu"));
  EXPECT_EQ(plain.infer(input_).objectness, plain.infer(dark).objectness);
}

// The class prior's bias moves the class decision and nothing else; within_kind keeps the
// network's thing-or-stuff choice.
TEST_F(InferenceTest, ClassLogitBiasMovesOnlyTheClass) {
  // The embedding heads on every voxel: by default they follow the class (test above).
  InferenceOptions everywhere = inferenceOptions(1, "cpu");
  everywhere.embedding_heads_on_things = false;
  const auto plain = PanopticNetwork::load(path("net.pt"), everywhere);
  const auto classes = static_cast<std::size_t>(plain.architecture().num_classes);
  const auto a = plain.infer(input_);
  std::size_t thing_points = 0;
  for (const auto c : a.semantic) thing_points += c <= 8 ? 1 : 0;
  ASSERT_GT(thing_points, 0u);
  ASSERT_LT(thing_points, a.semantic.size());  // both kinds, or the test below says nothing

  InferenceOptions o = everywhere;
  o.class_logit_bias.assign(classes, 0.0f);
  o.class_logit_bias[2] = 1000.0f;  // learning class 3, a thing
  o.bias_keeps_kind = false;
  const auto all = PanopticNetwork::load(path("net.pt"), o).infer(input_);
  ASSERT_EQ(all.semantic.size(), a.semantic.size());
  for (const auto c : all.semantic) ASSERT_EQ(c, 3);
  EXPECT_EQ(a.objectness, all.objectness);
  EXPECT_EQ(a.embedding, all.embedding);

  o.bias_keeps_kind = true;
  const auto kind = PanopticNetwork::load(path("net.pt"), o).infer(input_);
  for (std::size_t i = 0; i < a.semantic.size(); ++i) ASSERT_EQ(kind.semantic[i], a.semantic[i] <= 8 ? 3 : a.semantic[i]) << i;

  // A zero bias is no bias.
  o.class_logit_bias.assign(classes, 0.0f);
  EXPECT_EQ(PanopticNetwork::load(path("net.pt"), o).infer(input_).semantic, a.semantic);
}

TEST_F(InferenceTest, ClassLogitBiasOfTheWrongSizeIsAClearError) {
  InferenceOptions o = inferenceOptions(1, "cpu");
  o.class_logit_bias.assign(7, 0.0f);
  try {
    PanopticNetwork::load(path("net.pt"), o);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kMismatch);
    EXPECT_NE(std::string(e.what()).find("class_logit_bias"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("7 values"), std::string::npos) << e.what();
  }
  o.class_logit_bias.assign(static_cast<std::size_t>(PanopticNetwork::load(path("net.pt")).architecture().num_classes), 0.0f);
  o.class_logit_bias[0] = std::nanf("");
  EXPECT_THROW(PanopticNetwork::load(path("net.pt"), o), Error);
}

// Test-time flips average the network's objectness over the volume and its mirror images, each
// point taking its voxel's: the same, point by point, as the plain network run on each mirrored
// volume (the centre mirrors with the points, so the voxels do too, but for the few points that
// lie on a voxel border, which change voxel-mates). Where all passes pick one class, it stays.
TEST_F(InferenceTest, TestTimeFlipsAverageThePassesOverTheMirroredVolumes) {
  const auto plain = PanopticNetwork::load(path("net.pt"), inferenceOptions(1, "cpu"));
  const auto mirrored = [&](float sx, float sy) {
    NetworkInput m = input_;
    for (std::size_t i = 0; i < m.size(); ++i) {
      m.xyzt[4 * i] *= sx;
      m.xyzt[4 * i + 1] *= sy;
    }
    return plain.infer(m);
  };
  const std::vector<NetworkOutput> passes = {plain.infer(input_), mirrored(1, -1), mirrored(-1, 1), mirrored(-1, -1)};
  for (const int flips : {1, 3}) {
    InferenceOptions o = inferenceOptions(1, "cpu");
    o.test_time_flips = flips;
    const auto out = PanopticNetwork::load(path("net.pt"), o).infer(input_);
    const std::size_t n = input_.size();
    ASSERT_EQ(out.size(), n);
    std::size_t moved = 0, agreed = 0, off = 0;
    for (std::size_t i = 0; i < n; ++i) {
      float mean = 0.0f;
      bool same_class = true;
      for (int k = 0; k <= flips; ++k) {
        mean += passes[static_cast<std::size_t>(k)].objectness[i] / static_cast<float>(flips + 1);
        same_class = same_class && passes[static_cast<std::size_t>(k)].semantic[i] == passes[0].semantic[i];
      }
      off += std::abs(out.objectness[i] - mean) > 1e-5f ? 1 : 0;
      EXPECT_NEAR(out.objectness[i], mean, 0.02f) << "flips " << flips << ", point " << i;
      moved += std::abs(out.objectness[i] - passes[0].objectness[i]) > 1e-4f ? 1 : 0;
      if (same_class) {
        ++agreed;
        EXPECT_EQ(out.semantic[i], passes[0].semantic[i]) << "flips " << flips << ", point " << i;
      }
    }
    EXPECT_GT(moved, n / 10) << "the mirrored passes changed nothing (flips " << flips << ")";
    EXPECT_LT(off, n / 200) << "flips " << flips;
    EXPECT_GT(agreed, n / 10);
  }
  InferenceOptions bad = inferenceOptions(1, "cpu");
  bad.test_time_flips = 4;
  try {
    PanopticNetwork::load(path("net.pt"), bad);
    FAIL() << "4 flips were accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.where(), "test_time_flips");
  }
}

TEST_F(InferenceTest, CudaWithoutCudaIsAClearError) {
  if (torch::cuda::is_available()) GTEST_SKIP() << "CUDA is available here";
  try {
    PanopticNetwork::load(path("net.pt"), inferenceOptions(1, "cuda"));
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.where(), "device");
    EXPECT_NE(std::string(e.what()).find("CUDA"), std::string::npos);
  }
}

}  // namespace
}  // namespace pls4d::model
