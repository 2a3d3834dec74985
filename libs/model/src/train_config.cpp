#include "pls4d/model/train_config.hpp"

#include <filesystem>

#include "pls4d/core/paths.hpp"
#include "yaml_fields.hpp"

namespace pls4d::model {

TrainConfig parseTrainConfig(const std::string& yaml_text, const std::string& source) {
  const YAML::Node root = detail::parseYaml(yaml_text, source);
  detail::Fields top(root, source, "");
  TrainConfig c;
  c.source = source;
  detail::Fields f(top.child("train"), source, "train");
  detail::Fields l(top.child("losses"), source, "losses");
  top.rejectUnknown();

  f.required("model", c.model);
  f.required("learning_rate", c.learning_rate);
  f.required("momentum", c.momentum);
  f.required("weight_decay", c.weight_decay);
  f.required("gradient_clip", c.gradient_clip);
  f.required("lr_decay_per_1000", c.lr_decay_per_1000);
  f.required("iterations", c.iterations);
  f.required("pretrain_iterations", c.pretrain_iterations);
  f.required("tau", c.tau);
  f.required("objectness_sigma", c.objectness_sigma);
  f.required("sphere_radius", c.sphere_radius);
  f.required("max_points", c.max_points);
  f.required("rotate_z", c.rotate_z);
  f.required("scale_min", c.scale_min);
  f.required("scale_max", c.scale_max);
  f.required("flip_x", c.flip_x);
  f.required("noise_sigma", c.noise_sigma);
  f.required("log_every", c.log_every);
  f.required("validate_every", c.validate_every);
  f.required("checkpoint_every", c.checkpoint_every);
  f.required("validation_volumes", c.validation_volumes);
  f.required("threads", c.threads);
  f.required("seed", c.seed);
  f.rejectUnknown();
  l.required("objectness_weight", c.losses.objectness_weight);
  l.required("instance_weight", c.losses.instance_weight);
  l.required("variance_weight", c.losses.variance_weight);
  l.required("objectness_positive_weight", c.losses.objectness_positive_weight);
  l.required("seed_objectness", c.losses.seed_objectness);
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
  return c;
}

TrainConfig loadTrainConfig(const std::string& path) {
  return parseTrainConfig(detail::readTextFile(path, "training configuration"), path);
}

std::string modelConfigPath(const TrainConfig& config) {
  if (std::filesystem::exists(config.model)) return config.model;
  return configPath("model/" + config.model + ".yaml");
}

}  // namespace pls4d::model
