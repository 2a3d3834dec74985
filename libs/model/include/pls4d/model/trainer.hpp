#pragma once
// Training of the panoptic network (paper Sec. 3.1): 4D volumes from ground truth, class-balanced
// sphere crops, augmentation, SGD with a pre-training phase, periodic validation (metrics
// library), checkpoints and resume. Torch-free: the `pls4d train` command includes it.
#include <cstddef>
#include <string>
#include <vector>

#include "pls4d/model/train_config.hpp"

namespace pls4d::model {

// SemanticKITTI-layout sequences: ROOT/sequences/NN with labels and poses. Empty `sequences`
// means every sequence under ROOT; listed sequences absent from ROOT are skipped (several roots
// may share one list); `exclude` drops sequences (the validation ones).
struct DataSource {
  std::string root;
  std::vector<std::string> sequences;
  std::vector<std::string> exclude;
};

struct TrainRequest {
  std::vector<DataSource> train;
  std::vector<DataSource> validation;  // may be empty (no validation then)
  std::vector<DataSource> paste;       // only instances for copy-paste come from these (e.g. synthetic)
  std::string out_dir;                 // model.pt, best.pt, optimizer.pt, train_log.jsonl
  bool resume = true;                  // continue from out_dir/model.pt when present
  // Weights to start from when not resuming (fine-tuning a pre-trained model); empty = random.
  std::string init_checkpoint;
};

struct TrainSummary {
  int iterations = 0;         // last iteration reached
  std::string checkpoint;     // out_dir/model.pt
  double last_loss = 0.0;
  double best_s_cls = -1.0;   // best validation S_cls (mean IoU incl. class 0), -1 without validation
  std::size_t paste_bank = 0;  // instances copy-paste could draw from
  long pasted = 0;             // instances pasted into this run's training volumes
  long mixed = 0;              // training volumes that took a sector of another scene
};

// Throws pls4d::Error for unreadable data (kIo/kFormat naming the file), sequences without
// labels or poses (kMismatch), an unwritable out_dir (kIo), a resume checkpoint of another
// architecture (kMismatch naming the field).
TrainSummary train(const TrainConfig& config, const TrainRequest& request);

}  // namespace pls4d::model
