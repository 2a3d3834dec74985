#pragma once
// Checkpoint files (format 2): one pickled dict, as torch.save writes it, holding a format tag and
// version, the architecture's YAML text, free metadata and every parameter and buffer by name (a
// str -> Tensor dict). Loading rebuilds the
// network from the stored YAML and checks every name and shape, so a wrong file never loads
// half-way. Model code only: includes torch.
#include <string>

#include "pls4d/model/network.hpp"

namespace pls4d::model {

constexpr int kCheckpointFormatVersion = 2;

struct CheckpointInfo {
  Architecture architecture;
  std::string metadata;  // free text (the trainer stores JSON: iteration, losses, metrics)
};

// Throws pls4d::Error (kIo) when the file cannot be written.
void saveCheckpoint(const std::string& path, PanopticNet& net, const std::string& metadata = "");

// Builds the network the checkpoint describes and loads its weights. Throws pls4d::Error naming
// the file: kIo (missing), kModel (not a checkpoint, other format version, missing, unexpected or
// wrongly shaped parameter, named), kConfig (stored YAML invalid).
PanopticNet loadCheckpoint(const std::string& path, CheckpointInfo* info = nullptr);

// Loads the weights into an existing network; its architecture must equal the stored one
// (kMismatch naming the first differing field otherwise), or, with `fine_tuning`, differ only as
// fineTuneDifference allows: appended inputs (their weights start at 0) and another first_grid.
void loadCheckpointInto(const std::string& path, PanopticNet& net, CheckpointInfo* info = nullptr,
                        bool fine_tuning = false);

// Reads only the stored architecture and metadata (cheap: no network is built).
CheckpointInfo readCheckpointInfo(const std::string& path);

}  // namespace pls4d::model
