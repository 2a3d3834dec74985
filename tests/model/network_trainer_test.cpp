#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "pls4d/core/error.hpp"
#include "pls4d/core/paths.hpp"
#include "pls4d/model/architecture.hpp"
#include "pls4d/model/checkpoint.hpp"
#include "pls4d/model/network.hpp"
#include "pls4d/model/trainer.hpp"
#include "pls4d/testing/test_paths.hpp"

namespace pls4d::model {
namespace {

TrainConfig quickConfig() {
  auto c = loadTrainConfig(configPath("train.yaml"));
  c.model = "tiny_test";
  c.iterations = 6;
  c.pretrain_iterations = 3;
  c.log_every = 2;
  c.validate_every = 3;
  c.checkpoint_every = 3;
  c.validation_volumes = 1;
  c.max_points = 2000;
  c.threads = 1;
  return c;
}

TEST(TrainerTest, MissingDatasetIsAnErrorNamingIt) {
  pls4d::testing::TempDir out("pls4d-train");
  TrainRequest req;
  req.train.push_back({"/nonexistent/kitti", {}, {}});
  req.out_dir = out.path().string();
  try {
    train(quickConfig(), req);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/kitti"), std::string::npos) << e.what();
  }
}

TEST(TrainerTest, TrainsValidatesCheckpointsAndResumesOnRealFrames) {
  PLS4D_REQUIRE_REAL_DATA(root);
  pls4d::testing::TempDir out("pls4d-train");
  TrainRequest req;
  req.train.push_back({root.string(), {"00"}, {}});
  req.validation.push_back({root.string(), {"04"}, {}});
  req.out_dir = out.path().string();
  auto c = quickConfig();
  const auto first = train(c, req);
  EXPECT_EQ(first.iterations, 6);
  EXPECT_GE(first.best_s_cls, 0.0);
  EXPECT_TRUE(std::filesystem::exists(out.path() / "best.pt"));
  EXPECT_TRUE(std::isfinite(first.last_loss));
  // Every validation logs the semantic scores and the single-volume LSTQ, all in [0, 1].
  int validations = 0;
  std::ifstream log(out.path() / "train_log.jsonl");
  for (std::string line; std::getline(log, line);) {
    const auto j = nlohmann::json::parse(line);
    if (!j.contains("val_s_cls")) continue;
    ++validations;
    for (const char* key : {"val_s_cls", "val_iou_things", "val_iou_stuff", "val_s_assoc", "val_lstq"}) {
      ASSERT_TRUE(j.contains(key)) << line;
      EXPECT_GE(j.at(key).get<double>(), 0.0) << key;
      EXPECT_LE(j.at(key).get<double>(), 1.0) << key;
    }
    EXPECT_NEAR(j.at("val_lstq").get<double>(),
                std::sqrt(j.at("val_s_assoc").get<double>() * j.at("val_s_cls").get<double>()), 1e-9);
  }
  EXPECT_EQ(validations, 2);  // at iterations 3 and 6
  c.iterations = 8;
  const auto second = train(c, req);
  EXPECT_EQ(second.iterations, 8);
  const auto meta = nlohmann::json::parse(readCheckpointInfo(second.checkpoint).metadata);
  EXPECT_EQ(meta.at("iteration").get<int>(), 8);
}

// Largest absolute difference between the trainable parameters of two checkpoints.
double parameterDistance(const std::string& a, const std::string& b) {
  const auto arch = loadArchitecture(configPath("model/tiny_test.yaml"));
  PanopticNet na(arch), nb(arch);
  loadCheckpointInto(a, na);
  loadCheckpointInto(b, nb);
  const auto pa = na->parameters(), pb = nb->parameters();
  double d = 0.0;
  for (std::size_t i = 0; i < pa.size(); ++i) d = std::max(d, (pa[i] - pb[i]).abs().max().item<double>());
  return d;
}

TEST(TrainerTest, InitStartsFromAnotherRunsWeightsWithClassWeightsAndDropout) {
  PLS4D_REQUIRE_REAL_DATA(root);
  pls4d::testing::TempDir pre("pls4d-pretrain"), tuned("pls4d-finetune"), fresh("pls4d-fresh");
  TrainRequest req;
  req.train.push_back({root.string(), {"04"}, {}});
  auto c = quickConfig();
  c.validation_volumes = 0;
  c.point_dropout = 0.5;
  c.losses.class_weighting = ClassWeighting::kInverseSqrtFrequency;
  c.copy_paste_instances = 4;
  req.out_dir = pre.path().string();
  const auto first = train(c, req);
  ASSERT_TRUE(std::isfinite(first.last_loss));
  EXPECT_GT(first.paste_bank, 10u);  // 04 has parked cars
  EXPECT_GT(first.pasted, 0);
  c.copy_paste_instances = 0;
  // A learning rate too small to move anything: the run keeps the weights it starts from.
  c.learning_rate = 1e-30;
  c.weight_decay = 0.0;
  c.iterations = 2;
  c.pretrain_iterations = 1;
  req.out_dir = tuned.path().string();
  req.init_checkpoint = first.checkpoint;
  const auto init = train(c, req);
  EXPECT_EQ(init.pasted, 0);
  EXPECT_LT(parameterDistance(init.checkpoint, first.checkpoint), 1e-6);
  // Without --init it keeps the random initialisation instead, far from the trained weights.
  req.out_dir = fresh.path().string();
  req.init_checkpoint.clear();
  const auto scratch = train(c, req);
  EXPECT_GT(parameterDistance(scratch.checkpoint, first.checkpoint), 1e-4);
}

// Fine-tuning a network with the remission input from one without: the first kernel's
// remission column starts at 0 and moves only if the trainer feeds the points' remission.
TEST(TrainerTest, FineTuningWithRemissionLearnsItsWeightsFromZero) {
  PLS4D_REQUIRE_REAL_DATA(root);
  pls4d::testing::TempDir pre("pls4d-pretrain"), tuned("pls4d-remission");
  TrainRequest req;
  req.train.push_back({root.string(), {"04"}, {}});
  auto c = quickConfig();
  c.validation_volumes = 0;
  c.iterations = 2;
  c.pretrain_iterations = 1;
  req.out_dir = pre.path().string();
  const auto first = train(c, req);
  auto yaml = loadArchitecture(configPath("model/tiny_test.yaml")).yaml_text;
  yaml.replace(yaml.find("in_features: 2"), 14, "inputs: [one, z, remission]");
  const auto model = (tuned.path() / "tiny_remission.yaml").string();
  std::ofstream(model) << yaml;
  c.model = model;
  c.iterations = 4;
  req.out_dir = (tuned.path() / "run").string();
  req.init_checkpoint = first.checkpoint;
  const auto second = train(c, req);
  ASSERT_TRUE(std::isfinite(second.last_loss));
  const auto net = loadCheckpoint(second.checkpoint);
  EXPECT_TRUE(net->architecture().reads(InputFeature::kRemission));
  for (const auto& p : net->named_parameters()) {
    if (p.key() != "encoder0.conv.weights") continue;
    EXPECT_GT(p.value().select(1, 2).abs().max().item<double>(), 1e-6);
  }
}

// Sampled by the network's own predictions, the past scans of a volume are drawn from where the
// network put objects when it last held that scan as the current one, not from the true objects:
// the same seed then trains on other points, so the run ends elsewhere.
TEST(TrainerTest, PastScansSampledByOwnPredictionsTrainOnOtherVolumes) {
  PLS4D_REQUIRE_REAL_DATA(root);
  pls4d::testing::TempDir truth_dir("pls4d-truth"), own_dir("pls4d-own");
  TrainRequest req;
  req.train.push_back({root.string(), {"04"}, {}});
  auto c = quickConfig();
  c.validation_volumes = 0;
  c.iterations = 16;
  c.pretrain_iterations = 0;
  c.copy_paste_instances = 0;
  req.out_dir = truth_dir.path().string();
  const auto truth = train(c, req);
  c.past_scan_sampling = PastScanSampling::kOwnPredictions;
  req.out_dir = own_dir.path().string();
  const auto own = train(c, req);
  ASSERT_TRUE(std::isfinite(truth.last_loss));
  ASSERT_TRUE(std::isfinite(own.last_loss));
  EXPECT_NE(truth.last_loss, own.last_loss);
  const auto a = loadCheckpoint(truth.checkpoint), b = loadCheckpoint(own.checkpoint);
  double differ = 0.0;
  const auto pa = a->named_parameters(), pb = b->named_parameters();
  for (const auto& p : pa) differ += (p.value() - pb[p.key()]).abs().sum().item<double>();
  EXPECT_GT(differ, 0.0);
}

// Scene mixing draws the other scene from another sequence and trains on the mixed volumes: as
// many volumes mixed as the probability says (all at 1), none at 0, and other weights than
// without it from the same seed.
TEST(TrainerTest, SceneMixingTrainsOnVolumesOfTwoSequences) {
  PLS4D_REQUIRE_REAL_DATA(root);
  pls4d::testing::TempDir plain_dir("pls4d-plain"), mixed_dir("pls4d-mixed");
  TrainRequest req;
  req.train.push_back({root.string(), {"04", "07"}, {}});
  auto c = quickConfig();
  c.validation_volumes = 0;
  c.iterations = 8;
  c.pretrain_iterations = 0;
  c.copy_paste_instances = 0;
  c.scene_mix = 0.0;
  req.out_dir = plain_dir.path().string();
  const auto plain = train(c, req);
  EXPECT_EQ(plain.mixed, 0);
  c.scene_mix = 1.0;
  req.out_dir = mixed_dir.path().string();
  const auto mixed = train(c, req);
  ASSERT_TRUE(std::isfinite(mixed.last_loss));
  EXPECT_EQ(mixed.mixed, mixed.iterations);
  EXPECT_GT(parameterDistance(plain.checkpoint, mixed.checkpoint), 1e-6);
}

}  // namespace
}  // namespace pls4d::model
