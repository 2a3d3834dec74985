# Leave-sequences-out cross-validation of the training recipe (scripts/crossval, issue 13).
# Paths are relative to the repository root.
crossval:
  dataset: ../shared/data/semantickitti-mini   # the 8 real sequences
  train_config: config/train.yaml
  model: cpu_small_remission
  # Stage 1's architecture: cpu_small's committed pre-training (synthetic remission is drawn per
  # material, not measured), which the folds widen by the remission input (its weights start at 0).
  pretrain_model: cpu_small
  # Stage 1, shared by every fold: synthetic pre-training (no real frame, so no fold leaks).
  synthetic:
    sequences: 4          # seeds seed .. seed + 3
    frames: 40
    seed: 0
  pretrain_iterations: 8000
  # Committed stage-1 milestones (model, optimiser, log) that a run without OUT/pretrain resumes
  # from; {model} is the architecture (a model without one starts from scratch).
  pretrain_checkpoint: config/model/checkpoints/synthetic-pretrain-{model}
  # Synthetic scenes have instances enough; copy-paste is for the instance-poor real sequences.
  pretrain_copy_paste_instances: 0
  # Held-out synthetic data, never trained on: the pre-training's validation and one target.
  synthetic_test:
    sequences: 1
    frames: 20
    seed: 100
  # Stage 2, per fold: fine-tuning on the fold's real training sequences from the stage-1 weights.
  finetune_iterations: 4000
  finetune_pretrain_iterations: 0   # the instance losses are on from the start: stage 1 did the warm-up
  # Instances of the synthetic training sequences are pasted into the real volumes too (with the
  # fold's own real ones; config/train.yaml copy_paste_instances sets how many).
  finetune_paste_synthetic: true
  # Each fold holds out two sequences: one of the city sequences the earlier models trained on and
  # one of the highway / country ones, so every fold sees both kinds in training.
  folds:
    - {name: a, held_out: ["00", "01"]}
    - {name: b, held_out: ["02", "07"]}
    - {name: c, held_out: ["04", "09"]}
    - {name: d, held_out: ["06", "10"]}
