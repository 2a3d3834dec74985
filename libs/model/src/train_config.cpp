#include "pls4d/model/train_config.hpp"

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "pls4d/core/error.hpp"
#include "pls4d/core/paths.hpp"
#include "pls4d/core/yaml_section.hpp"

namespace pls4d::model {

PastScanSampling parsePastScanSampling(const std::string& text, const std::string& where) {
  if (text == "ground_truth") return PastScanSampling::kGroundTruth;
  if (text == "own_predictions") return PastScanSampling::kOwnPredictions;
  throw Error(ErrorCode::kConfig, where, "'" + text + "' is not ground_truth or own_predictions");
}

const char* toString(PastScanSampling sampling) {
  return sampling == PastScanSampling::kOwnPredictions ? "own_predictions" : "ground_truth";
}

TrainConfig parseTrainConfig(const std::string& yaml_text, const std::string& source) {
  const YAML::Node root = yaml::parseYaml(yaml_text, source);
  auto top = yaml::YamlSection::topLevel(root, source);
  auto f = top.section("train");
  auto l = top.section("losses");
  top.rejectUnknown();
  TrainConfig c;
  c.source = source;

  c.model = f.get<std::string>("model");
  c.learning_rate = f.get<double>("learning_rate");
  c.momentum = f.get<double>("momentum");
  c.weight_decay = f.get<double>("weight_decay");
  c.gradient_clip = f.get<double>("gradient_clip");
  c.lr_decay_per_1000 = f.get<double>("lr_decay_per_1000");
  c.iterations = f.get<int>("iterations");
  c.pretrain_iterations = f.get<int>("pretrain_iterations");
  c.tau = f.get<int>("tau");
  c.objectness_sigma = f.get<double>("objectness_sigma");
  c.past_scan_sampling =
      parsePastScanSampling(f.get<std::string>("past_scan_sampling", "ground_truth"), f.where("past_scan_sampling"));
  c.sphere_radius = f.get<double>("sphere_radius");
  c.max_points = f.get<int>("max_points");
  c.rotate_z = f.get<bool>("rotate_z");
  c.scale_min = f.get<double>("scale_min");
  c.scale_max = f.get<double>("scale_max");
  c.flip_x = f.get<bool>("flip_x");
  c.noise_sigma = f.get<double>("noise_sigma");
  c.point_dropout = f.get<double>("point_dropout", 0.0);
  c.copy_paste_instances = f.get<int>("copy_paste_instances", 0);
  c.scene_mix = f.get<double>("scene_mix", 0.0);
  c.scene_mix_min_width_deg = f.get<double>("scene_mix_min_width_deg", c.scene_mix_min_width_deg);
  c.scene_mix_max_width_deg = f.get<double>("scene_mix_max_width_deg", c.scene_mix_max_width_deg);
  c.log_every = f.get<int>("log_every");
  c.validate_every = f.get<int>("validate_every");
  c.checkpoint_every = f.get<int>("checkpoint_every");
  c.validation_volumes = f.get<int>("validation_volumes");
  c.threads = f.get<int>("threads");
  c.seed = f.get<std::uint64_t>("seed");
  f.rejectUnknown();
  c.losses.objectness_weight = l.get<double>("objectness_weight");
  c.losses.instance_weight = l.get<double>("instance_weight");
  c.losses.variance_weight = l.get<double>("variance_weight");
  c.losses.objectness_positive_weight = l.get<double>("objectness_positive_weight");
  c.losses.seed_objectness = l.get<double>("seed_objectness");
  c.losses.class_weighting =
      parseClassWeighting(l.get<std::string>("class_weighting", "none"), l.where("class_weighting"));
  c.losses.max_class_weight = l.get<double>("max_class_weight", c.losses.max_class_weight);
  l.rejectUnknown();

  f.positive("learning_rate", c.learning_rate);
  f.inRange("momentum", c.momentum, 0.0, 0.9999);
  f.inRange("weight_decay", c.weight_decay, 0.0, 1.0);
  f.positive("gradient_clip", c.gradient_clip);
  f.inRange("lr_decay_per_1000", c.lr_decay_per_1000, 1e-6, 1.0);
  f.positive("iterations", c.iterations);
  f.inRange("pretrain_iterations", c.pretrain_iterations, 0, c.iterations);
  f.inRange("tau", c.tau, 1, 8);
  f.positive("objectness_sigma", c.objectness_sigma);
  f.positive("sphere_radius", c.sphere_radius);
  f.inRange("max_points", c.max_points, 100, 10000000);
  f.positive("scale_min", c.scale_min);
  f.inRange("scale_max", c.scale_max, c.scale_min, 10.0);
  f.inRange("noise_sigma", c.noise_sigma, 0.0, 1.0);
  f.inRange("point_dropout", c.point_dropout, 0.0, 0.95);
  f.inRange("copy_paste_instances", c.copy_paste_instances, 0, 64);
  f.inRange("scene_mix", c.scene_mix, 0.0, 1.0);
  f.inRange("scene_mix_min_width_deg", c.scene_mix_min_width_deg, 1.0, 360.0);
  f.inRange("scene_mix_max_width_deg", c.scene_mix_max_width_deg, c.scene_mix_min_width_deg, 360.0);
  if (c.scene_mix > 0 && c.past_scan_sampling == PastScanSampling::kOwnPredictions) {
    throw Error(ErrorCode::kConfig, f.where("scene_mix"),
                "scene mixing needs past_scan_sampling: ground_truth (a mixed volume has no scan to remember predictions of)");
  }
  f.positive("log_every", c.log_every);
  f.positive("validate_every", c.validate_every);
  f.positive("checkpoint_every", c.checkpoint_every);
  f.inRange("validation_volumes", c.validation_volumes, 0, 100000);
  f.inRange("threads", c.threads, 1, 256);
  l.inRange("objectness_weight", c.losses.objectness_weight, 0.0, 1e6);
  l.inRange("instance_weight", c.losses.instance_weight, 0.0, 1e6);
  l.inRange("variance_weight", c.losses.variance_weight, 0.0, 1e6);
  l.inRange("objectness_positive_weight", c.losses.objectness_positive_weight, 0.0, 1e6);
  l.inRange("seed_objectness", c.losses.seed_objectness, 0.0, 1.0);
  l.inRange("max_class_weight", c.losses.max_class_weight, 1.0, 1e6);
  return c;
}

TrainConfig loadTrainConfig(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error(ErrorCode::kIo, path, "cannot open training configuration");
  std::stringstream ss;
  ss << in.rdbuf();
  return parseTrainConfig(ss.str(), path);
}

std::string modelConfigPath(const TrainConfig& config) {
  if (std::filesystem::exists(config.model)) return config.model;
  return configPath("model/" + config.model + ".yaml");
}

}  // namespace pls4d::model
