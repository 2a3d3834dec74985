// pls4d train: trains the panoptic network (libs/model trainer) on SemanticKITTI-layout data.
#include <filesystem>
#include <string>
#include <vector>

#include <spdlog/spdlog.h>

#include "commands.hpp"
#include "pls4d/core/error.hpp"
#include "pls4d/core/paths.hpp"
#include "pls4d/model/trainer.hpp"

namespace pls4d::cli {

Command addTrainCommand(CLI::App& parent) {
  struct Options {
    std::string config = configPath("train.yaml");
    std::vector<std::string> datasets;
    std::vector<std::string> sequences;
    std::vector<std::string> val_sequences;
    std::vector<std::string> val_datasets;
    std::string init;
    std::vector<std::string> paste_datasets;
    std::string out;
    std::string model;
    int iterations = 0;
    int pretrain_iterations = -1;
    int copy_paste_instances = -1;
    bool no_resume = false;
  };
  auto o = std::make_shared<Options>();
  auto* app = parent.add_subcommand("train", "Train the panoptic network (4D volumes from ground truth)");
  app->add_option("--config", o->config, "training configuration (config/train.yaml)")->check(CLI::ExistingFile);
  app->add_option("--dataset", o->datasets, "SemanticKITTI root(s) with sequences/NN; repeatable")->required();
  app->add_option("--sequences", o->sequences, "training sequences (default: all but the validation ones)");
  app->add_option("--val-sequences", o->val_sequences, "validation sequences (mIoU/S_cls during training)");
  app->add_option("--val-dataset", o->val_datasets,
                  "root(s) the validation sequences come from and are held out of (default: every --dataset; "
                  "e.g. hold real 07 out but train on synthetic 07); repeatable");
  app->add_option("--copy-paste-instances", o->copy_paste_instances,
                  "overrides the configured copy-paste (instances pasted per volume, at most; 0 = off)")
      ->check(CLI::Range(0, 64));
  app->add_option("--paste-dataset", o->paste_datasets,
                  "root(s) whose thing instances are pasted into the training volumes but which are not trained on "
                  "(e.g. synthetic data while fine-tuning on real); repeatable");
  app->add_option("--init", o->init, "start from this checkpoint's weights (fine-tuning) unless --out holds one to resume")
      ->check(CLI::ExistingFile);
  app->add_option("--out", o->out, "output folder: model.pt, best.pt, optimizer.pt, train_log.jsonl")->required();
  app->add_option("--model", o->model, "architecture: config/model/NAME.yaml or a path (overrides the config)");
  app->add_option("--iterations", o->iterations, "overrides the configured iteration count");
  app->add_option("--pretrain-iterations", o->pretrain_iterations,
                  "overrides the configured pre-training phase (cross-entropy + objectness only); 0 when fine-tuning")
      ->check(CLI::NonNegativeNumber);
  app->add_flag("--no-resume", o->no_resume, "start afresh even when --out holds a checkpoint");
  return {app, [o]() {
            auto config = model::loadTrainConfig(o->config);
            if (!o->model.empty()) config.model = o->model;
            if (o->iterations > 0) config.iterations = o->iterations;
            if (o->pretrain_iterations >= 0) config.pretrain_iterations = o->pretrain_iterations;
            if (o->copy_paste_instances >= 0) config.copy_paste_instances = o->copy_paste_instances;
            if (config.pretrain_iterations > config.iterations) config.pretrain_iterations = config.iterations / 10;
            model::TrainRequest req;
            req.out_dir = o->out;
            req.resume = !o->no_resume;
            req.init_checkpoint = o->init;
            for (const auto& root : o->paste_datasets) req.paste.push_back({root, {}, {}});
            const auto& val_roots = o->val_datasets.empty() ? o->datasets : o->val_datasets;
            const auto held_out = [&](const std::string& root) {
              return std::find(val_roots.begin(), val_roots.end(), root) != val_roots.end();
            };
            for (const auto& root : o->datasets)
              req.train.push_back({root, o->sequences, held_out(root) ? o->val_sequences : std::vector<std::string>{}});
            if (!o->val_sequences.empty())
              for (const auto& root : val_roots) req.validation.push_back({root, o->val_sequences, {}});
            const auto s = model::train(config, req);
            spdlog::info("train: done at iteration {}, checkpoint {}, best validation S_cls {:.2f}%, {} instance(s) pasted, "
                         "{} volume(s) mixed with another scene",
                         s.iterations, s.checkpoint, 100 * s.best_s_cls, s.pasted, s.mixed);
            return 0;
          }};
}

}  // namespace pls4d::cli
