// scripts/crossval on a small synthetic stand-in for the real sequences (tiny model, a few
// iterations): every held-out frame is scored once by a model that never trained on its
// sequence, the trainings resume, and a bad fold list is refused by name.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "pls4d/testing/process.hpp"
#include "pls4d/testing/test_paths.hpp"

namespace fs = std::filesystem;

namespace pls4d {
namespace {

class CrossvalScriptTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto pls4d = (testing::binaryDir() / "services" / "pls4d" / "pls4d").string();
    ASSERT_EQ(testing::runLogged(pls4d + " synth --out " + data().string() + " --sequences 3 --frames 3 --seed 7",
                                 tmp_.path() / "synth.log")
                  .rc,
              0);
  }
  fs::path data() const { return tmp_.path() / "data"; }
  fs::path out() const { return tmp_.path() / "out"; }
  fs::path config(const std::string& folds) const {
    const auto path = tmp_.path() / "crossval.yaml";
    std::ofstream(path) << "crossval:\n  dataset: " << data().string()
                        << "\n  train_config: config/train.yaml\n  model: tiny_test\n"
                           "  synthetic: {sequences: 1, frames: 3, seed: 50}\n  pretrain_iterations: 3\n"
                           "  pretrain_copy_paste_instances: 0\n  finetune_paste_synthetic: true\n"
                           "  synthetic_test: {sequences: 1, frames: 2, seed: 60}\n"
                           "  finetune_iterations: 2\n  finetune_pretrain_iterations: 0\n  folds:\n"
                        << folds;
    return path;
  }
  testing::CommandResult crossval(const std::string& args, const std::string& log) const {
    return testing::runLogged(std::string(PLS4D_SOURCE_DIR) + "/scripts/crossval --build " +
                                  testing::binaryDir().string() + " --out " + out().string() + " " + args,
                              tmp_.path() / log);
  }

  testing::TempDir tmp_{"pls4d-crossval"};
};

TEST_F(CrossvalScriptTest, ScoresEveryHeldOutFrameWithAModelThatNeverSawItsSequenceAndResumes) {
  const auto cfg = config("    - {name: a, held_out: [\"00\"]}\n    - {name: b, held_out: [\"01\", \"02\"]}\n");
  const auto r = crossval("--config " + cfg.string() + " --rows oracle", "crossval.log");
  ASSERT_EQ(r.rc, 0) << r.out;
  // No fold trained on a sequence it holds out.
  for (const auto& [fold, held] : {std::pair<std::string, std::vector<std::string>>{"a", {"00"}}, {"b", {"01", "02"}}}) {
    const auto log = testing::readFile(out() / ("fold_" + fold + ".log"));
    EXPECT_NE(log.find("weights initialised from " + (out() / "pretrain" / "model.pt").string()), std::string::npos)
        << log;
    // Fine-tuning pastes instances of the synthetic training data too; it does not train on it.
    EXPECT_NE(log.find((out() / "synth").string() + ":00 (3 frames) for copy-paste"), std::string::npos) << log;
    EXPECT_EQ(log.find((out() / "synth").string() + ":00 (3 frames) for training"), std::string::npos) << log;
    EXPECT_NE(log.find("copy-paste of up to"), std::string::npos) << log;
    for (const std::string s : {"00", "01", "02"}) {
      const bool loaded = log.find(data().string() + ":" + s + " (3 frames) for training") != std::string::npos;
      const bool held_out = std::find(held.begin(), held.end(), s) != held.end();
      EXPECT_NE(loaded, held_out) << "fold " << fold << ", sequence " << s << "\n" << log;
    }
  }
  // Pre-training validates on another root (--val-dataset) without holding its 00 out of training.
  const auto pre = testing::readFile(out() / "pretrain.log");
  EXPECT_EQ(pre.find("copy-paste of up to"), std::string::npos) << pre;
  EXPECT_NE(pre.find((out() / "synth").string() + ":00 (3 frames) for training"), std::string::npos) << pre;
  EXPECT_NE(pre.find((out() / "synth_test").string() + ":00 (2 frames) for validation"), std::string::npos) << pre;
  const auto j = nlohmann::json::parse(testing::readFile(out() / "crossval.json"));
  for (const char* row : {"tau4", "single"}) {
    EXPECT_EQ(j.at("pooled").at(row).at("frames").get<int>(), 9) << row;  // 3 sequences x 3 frames, once each
    const double lstq = j.at("pooled").at(row).at("lstq").get<double>();
    EXPECT_GE(lstq, 0.0);
    EXPECT_LE(lstq, 1.0);
  }
  EXPECT_EQ(j.at("folds").size(), 6u);  // 2 folds x 3 rows: single scan, tau 4 and the oracle
  // The oracle row bounds the chain: ground truth in the network's place scores far above it.
  EXPECT_GT(j.at("pooled").at("oracle").at("lstq").get<double>(), 0.5);
  EXPECT_GT(j.at("pooled").at("oracle").at("lstq").get<double>(), j.at("pooled").at("tau4").at("lstq").get<double>());
  EXPECT_NE(r.out.find("| `oracle` | oracle, tau 4 (bound) |"), std::string::npos) << r.out;
  EXPECT_EQ(j.at("synthetic_test").size(), 3u);  // pre-training + 2 folds
  EXPECT_NE(r.out.find("| **tau 4, importance** | **pooled** |"), std::string::npos) << r.out;
  // A second run trains no further: each training resumes at its last iteration.
  const auto again = crossval("--config " + cfg.string() + " --stage train", "again.log");
  ASSERT_EQ(again.rc, 0) << again.out;
  const auto resumed = testing::readFile(out() / "fold_b.log");
  EXPECT_NE(resumed.find("resumed from " + (out() / "fold_b" / "model.pt").string() + " at iteration 2"),
            std::string::npos)
      << resumed;
  // A variant scores other settings with the same fold models, apart from the shipped settings' results.
  const auto shipped_json = testing::readFile(out() / "crossval.json");
  const auto v = crossval("--config " + cfg.string() +
                              " --stage evaluate --rows single --variant strict --set clustering.yaml:seed_min_objectness:0.99"
                              " --set tracking.yaml:kalman/max_age:2",
                          "variant.log");
  ASSERT_EQ(v.rc, 0) << v.out;
  EXPECT_EQ(testing::readFile(out() / "crossval.json"), shipped_json);
  const auto vj = nlohmann::json::parse(testing::readFile(out() / "variants" / "strict" / "crossval.json"));
  EXPECT_EQ(vj.at("pooled").at("tau4").at("frames").get<int>(), 9);
  EXPECT_EQ(vj.at("folds").size(), 4u);  // 2 folds x (single scan, tau 4)
  const auto clustering = testing::readFile(out() / "variants" / "strict" / "config_tau4" / "clustering.yaml");
  EXPECT_NE(clustering.find("  seed_min_objectness: 0.99"), std::string::npos) << clustering;
  const auto tracking = testing::readFile(out() / "variants" / "strict" / "config_single" / "tracking.yaml");
  EXPECT_NE(tracking.find("    max_age: 2\n    min_detection_points"), std::string::npos) << tracking;  // kalman's, not association's
  EXPECT_NE(v.out.find("Variant strict"), std::string::npos) << v.out;
  // The report lists it under the shipped settings.
  const auto rep = crossval("--config " + cfg.string() + " --stage report", "report.log");
  ASSERT_EQ(rep.rc, 0) << rep.out;
  EXPECT_NE(rep.out.find("| shipped | config/ as committed |"), std::string::npos) << rep.out;
  EXPECT_NE(rep.out.find("| strict | `clustering.yaml:seed_min_objectness:0.99`, `tracking.yaml:kalman/max_age:2` |"),
            std::string::npos)
      << rep.out;
}

TEST_F(CrossvalScriptTest, EachModelStartsFromItsOwnCommittedPretrainingOrFromScratch) {
  const auto committed = tmp_.path() / "pretrain-tiny_test";
  fs::create_directories(committed);
  std::ofstream(committed / "model.pt") << "a tiny_test checkpoint";
  const auto cfg = config("    - {name: a, held_out: [\"00\"]}\n");
  std::ofstream(cfg, std::ios::app) << "  pretrain_checkpoint: " << (tmp_.path() / "pretrain-{model}").string() << "\n";
  // cpu_small has no committed pre-training here: tiny_test's is not used for it.
  const auto r = crossval("--config " + cfg.string() + " --model cpu_small --stage train --dry-run", "other.log");
  ASSERT_EQ(r.rc, 0) << r.out;
  EXPECT_NE(r.out.find("no committed pre-training of cpu_small (" + (tmp_.path() / "pretrain-cpu_small").string() +
                       "), so it starts from scratch"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("--model cpu_small"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(out() / "pretrain" / "model.pt"));
  const auto same = crossval("--config " + cfg.string() + " --stage train --dry-run", "same.log");
  ASSERT_EQ(same.rc, 0) << same.out;
  EXPECT_EQ(same.out.find("starts from scratch"), std::string::npos) << same.out;
}

// Stage 1 may train another architecture than the folds: the folds start from it with the
// inputs their model adds at zero weight (cpu_small_remission from cpu_small's pre-training).
TEST_F(CrossvalScriptTest, TheFoldsWidenAStage1OfAnotherArchitecture) {
  auto yaml = testing::readFile(fs::path(PLS4D_SOURCE_DIR) / "config" / "model" / "tiny_test.yaml");
  yaml.replace(yaml.find("in_features: 2"), 14, "inputs: [one, z, remission]");
  const auto wide = tmp_.path() / "tiny_remission.yaml";
  std::ofstream(wide) << yaml;
  const auto cfg = config("    - {name: a, held_out: [\"00\"]}\n");
  std::ofstream(cfg, std::ios::app) << "  pretrain_model: tiny_test\n";
  const auto r = crossval("--config " + cfg.string() + " --model " + wide.string() + " --pretrain-model tiny_test --stage train",
                          "widen.log");
  ASSERT_EQ(r.rc, 0) << r.out;
  const auto commands = testing::readFile(out() / "commands.txt");
  EXPECT_NE(commands.find("--model tiny_test --dataset " + (out() / "synth").string()), std::string::npos) << commands;
  EXPECT_NE(commands.find("--model " + wide.string() + " --dataset " + data().string()), std::string::npos) << commands;
  const auto fold = testing::readFile(out() / "fold_a.log");
  EXPECT_NE(fold.find("inputs [one, z] widened to the network's [one, z, remission]"), std::string::npos) << fold;
  // Without --pretrain-model, --model names stage 1's architecture too.
  const auto own = crossval("--config " + cfg.string() + " --model cpu_small --stage train --dry-run", "own.log");
  ASSERT_EQ(own.rc, 0) << own.out;
  EXPECT_EQ(own.out.find("--model tiny_test"), std::string::npos) << own.out;
}

TEST_F(CrossvalScriptTest, ASettingThatIsMalformedOrNamesNoKeyIsRefused) {
  const auto cfg = config("    - {name: a, held_out: [\"00\"]}\n");
  const auto bad = crossval("--config " + cfg.string() + " --stage evaluate --variant v --set seed_min_objectness=0.5", "bad.log");
  EXPECT_EQ(bad.rc, 2) << bad.out;
  EXPECT_NE(bad.out.find("--set seed_min_objectness=0.5: expected FILE:[SECTION/]KEY:VALUE"), std::string::npos) << bad.out;
  const auto loose = crossval("--config " + cfg.string() + " --stage evaluate --set clustering.yaml:gate_radius_m:3", "loose.log");
  EXPECT_EQ(loose.rc, 2) << loose.out;
  EXPECT_NE(loose.out.find("--set needs --variant"), std::string::npos) << loose.out;
  const auto none = crossval("--config " + cfg.string() + " --stage evaluate --variant v --set clustering.yaml:no_such_key:1",
                             "none.log");
  EXPECT_EQ(none.rc, 2) << none.out;
  EXPECT_NE(none.out.find("clustering.yaml: expected one 'no_such_key:' line, found 0"), std::string::npos) << none.out;
  // A key of another section is not taken for the named one's (gate_m is kalman's, not association's).
  const auto other = crossval("--config " + cfg.string() + " --stage evaluate --variant v --set tracking.yaml:association/gate_m:9",
                              "other.log");
  EXPECT_EQ(other.rc, 2) << other.out;
  EXPECT_NE(other.out.find("tracking.yaml: expected one 'gate_m:' line in association, found 0"), std::string::npos)
      << other.out;
}

// --seed: the folds fine-tune with a copy of the recipe that differs in train.seed alone; the
// shared pre-training keeps the recipe as it is.
TEST_F(CrossvalScriptTest, ASeedFineTunesTheFoldsWithTheRecipeDifferingInItsSeedAlone) {
  const auto cfg = config("    - {name: a, held_out: [\"00\"]}\n");
  const auto r = crossval("--config " + cfg.string() + " --seed 43 --stage train", "seed.log");
  ASSERT_EQ(r.rc, 0) << r.out;
  const auto copy = out() / "train_seed43.yaml";
  ASSERT_TRUE(fs::exists(copy));
  std::ifstream a(std::string(PLS4D_SOURCE_DIR) + "/config/train.yaml"), b(copy);
  std::string la, lb;
  int differ = 0;
  while (std::getline(a, la) && std::getline(b, lb)) {
    if (la == lb) continue;
    ++differ;
    EXPECT_EQ(lb, "  seed: 43") << la;
  }
  EXPECT_EQ(differ, 1);
  const auto commands = testing::readFile(out() / "commands.txt");
  EXPECT_NE(commands.find("--config " + copy.string() + " --model tiny_test --dataset " + data().string()),
            std::string::npos)
      << commands;  // the fold
  EXPECT_NE(commands.find("/config/train.yaml --model tiny_test --dataset " + (out() / "synth").string()),
            std::string::npos)
      << commands;  // the pre-training
}

// scripts/crossval_seeds: the trainings of each architecture, their mean and spread, and the
// difference of two architectures' means with its standard error; a folder without results is
// refused by name.
TEST_F(CrossvalScriptTest, SeedsArePooledPerArchitectureWithTheirSpread) {
  const auto write = [&](const std::string& name, const std::string& model, int seed, double tau4, double single) {
    fs::create_directories(tmp_.path() / name);
    nlohmann::json j;
    j["model"] = model;
    j["seed"] = seed;
    j["pooled"]["tau4"] = {{"lstq", tau4}, {"s_cls", 0.2}};
    j["pooled"]["single"] = {{"lstq", single}, {"s_cls", 0.2}};
    std::ofstream(tmp_.path() / name / "crossval.json") << j.dump();
    return (tmp_.path() / name).string();
  };
  const std::string folders = write("a1", "big", 1, 0.30, 0.32) + " " + write("a2", "big", 2, 0.26, 0.30) + " " +
                              write("b1", "small", 1, 0.25, 0.28) + " " + write("b2", "small", 2, 0.27, 0.30);
  const auto json = tmp_.path() / "seeds.json";
  const auto r = testing::runLogged(std::string(PLS4D_SOURCE_DIR) + "/scripts/crossval_seeds " + folders + " --json " +
                                        json.string(),
                                    tmp_.path() / "seeds.log");
  ASSERT_EQ(r.rc, 0) << r.out;
  const auto j = nlohmann::json::parse(testing::readFile(json));
  EXPECT_NEAR(j["models"]["big"]["tau4"]["mean"].get<double>(), 28.0, 1e-9);
  EXPECT_NEAR(j["models"]["big"]["tau4"]["sd"].get<double>(), 2.0 * std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(j["models"]["small"]["tau4"]["mean"].get<double>(), 26.0, 1e-9);
  EXPECT_NEAR(j["difference"]["tau4"]["mean"].get<double>(), 2.0, 1e-9);
  // sqrt(8 / 2 + 2 / 2)
  EXPECT_NEAR(j["difference"]["tau4"]["se"].get<double>(), std::sqrt(5.0), 1e-9);
  EXPECT_NE(r.out.find("`big` minus `small` +2.0 LSTQ points (standard error 2.2)"), std::string::npos) << r.out;
  const auto missing = testing::runLogged(std::string(PLS4D_SOURCE_DIR) + "/scripts/crossval_seeds " +
                                              (tmp_.path() / "nothing").string(),
                                          tmp_.path() / "missing.log");
  EXPECT_EQ(missing.rc, 2);
  EXPECT_NE(missing.out.find((tmp_.path() / "nothing" / "crossval.json").string()), std::string::npos) << missing.out;
}

TEST_F(CrossvalScriptTest, AFoldHoldingOutAMissingSequenceIsRefusedByName) {
  const auto r = crossval("--config " + config("    - {name: a, held_out: [\"00\", \"42\"]}\n").string(), "bad.log");
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_NE(r.out.find("fold a holds out sequence 42"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(out() / "pretrain"));
}

}  // namespace
}  // namespace pls4d
