#include "pls4d/model/checkpoint.hpp"

#include <filesystem>

#include "pls4d/core/error.hpp"

namespace pls4d::model {
namespace {

constexpr const char* kTag = "pls4d-checkpoint";

std::string shapeText(const torch::Tensor& t) {
  std::string s = "[";
  for (int64_t d = 0; d < t.dim(); ++d) s += (d ? ", " : "") + std::to_string(t.size(d));
  return s + "]";
}

// Everything a module's state is made of, by its dotted name.
std::vector<std::pair<std::string, torch::Tensor>> stateOf(torch::nn::Module& m) {
  std::vector<std::pair<std::string, torch::Tensor>> state;
  for (const auto& p : m.named_parameters()) state.emplace_back(p.key(), p.value());
  for (const auto& b : m.named_buffers()) state.emplace_back(b.key(), b.value());
  return state;
}

struct Stored {
  CheckpointInfo info;
  c10::Dict<std::string, at::Tensor> tensors;
};

Stored readStored(const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) throw Error(ErrorCode::kIo, path, "checkpoint file not found");
  torch::serialize::InputArchive archive;
  try {
    archive.load_from(path);
  } catch (const std::exception&) {  // c10::Error, and torch::jit::ErrorReport for unknown types
    throw Error(ErrorCode::kModel, path, "not a readable checkpoint archive");
  }
  c10::IValue tag, version, yaml, meta, tensors;
  if (!archive.try_read("tag", tag) || !tag.isString() || tag.toStringRef() != kTag) {
    throw Error(ErrorCode::kModel, path, "not a pls4d checkpoint (no '" + std::string(kTag) + "' tag)");
  }
  if (!archive.try_read("format_version", version) || !version.isInt() ||
      version.toInt() != kCheckpointFormatVersion) {
    throw Error(ErrorCode::kModel, path + ": format_version",
                "unsupported checkpoint format (this build reads version " + std::to_string(kCheckpointFormatVersion) + ")");
  }
  if (!archive.try_read("architecture_yaml", yaml) || !yaml.isString()) {
    throw Error(ErrorCode::kModel, path + ": architecture_yaml", "missing");
  }
  if (!archive.try_read("parameters", tensors) || !tensors.isGenericDict()) {
    throw Error(ErrorCode::kModel, path + ": parameters", "missing");
  }
  Stored s;
  s.info.architecture = parseArchitecture(yaml.toStringRef(), path + " (stored architecture)");
  if (archive.try_read("metadata", meta) && meta.isString()) s.info.metadata = meta.toStringRef();
  try {
    s.tensors = c10::impl::toTypedDict<std::string, at::Tensor>(tensors.toGenericDict());
  } catch (const c10::Error&) {  // a dict of other types
    throw Error(ErrorCode::kModel, path + ": parameters", "not a dict of tensors by name");
  }
  return s;
}

void loadState(const std::string& path, const Stored& s, PanopticNet& net) {
  const auto state = stateOf(*net);
  for (const auto& [name, tensor] : state) {
    const auto it = s.tensors.find(name);
    if (it == s.tensors.end()) throw Error(ErrorCode::kModel, path + ": " + name, "parameter missing from checkpoint");
    const auto& stored = it->value();
    if (stored.sizes() != tensor.sizes()) {
      throw Error(ErrorCode::kModel, path + ": " + name,
                  "shape " + shapeText(stored) + " in the checkpoint, the network expects " + shapeText(tensor));
    }
    if (stored.scalar_type() != tensor.scalar_type()) {
      throw Error(ErrorCode::kModel, path + ": " + name, "stored with another dtype");
    }
  }
  if (s.tensors.size() != state.size()) {
    for (const auto& kv : s.tensors) {
      bool known = false;
      for (const auto& st : state) known = known || st.first == kv.key();
      if (!known) throw Error(ErrorCode::kModel, path + ": " + kv.key(), "unexpected parameter in checkpoint");
    }
  }
  torch::NoGradGuard no_grad;
  for (auto& [name, tensor] : state) tensor.copy_(s.tensors.at(name));
}

}  // namespace

void saveCheckpoint(const std::string& path, PanopticNet& net, const std::string& metadata) {
  c10::Dict<std::string, at::Tensor> tensors;
  for (const auto& [name, tensor] : stateOf(*net)) tensors.insert(name, tensor.detach().cpu().clone());
  torch::serialize::OutputArchive archive;
  archive.write("tag", c10::IValue(std::string(kTag)));
  archive.write("format_version", c10::IValue(static_cast<int64_t>(kCheckpointFormatVersion)));
  archive.write("architecture_yaml", c10::IValue(net->architecture().yaml_text));
  archive.write("metadata", c10::IValue(metadata));
  archive.write("parameters", c10::IValue(tensors));
  // Write then rename, so that a crash mid-save never leaves a truncated checkpoint behind.
  const std::string tmp = path + ".tmp";
  try {
    archive.save_to(tmp);
  } catch (const c10::Error& e) {
    throw Error(ErrorCode::kIo, path, "cannot write checkpoint");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw Error(ErrorCode::kIo, path, "cannot write checkpoint: " + ec.message());
}

CheckpointInfo readCheckpointInfo(const std::string& path) { return readStored(path).info; }

PanopticNet loadCheckpoint(const std::string& path, CheckpointInfo* info) {
  const auto s = readStored(path);
  PanopticNet net(s.info.architecture);
  loadState(path, s, net);
  if (info) *info = s.info;
  return net;
}

void loadCheckpointInto(const std::string& path, PanopticNet& net, CheckpointInfo* info) {
  const auto s = readStored(path);
  const auto diff = firstDifference(s.info.architecture, net->architecture());
  if (!diff.empty()) {
    throw Error(ErrorCode::kMismatch, path + ": architecture." + diff,
                "checkpoint was trained with another value than the configured network (" +
                    net->architecture().source + ")");
  }
  loadState(path, s, net);
  if (info) *info = s.info;
}

}  // namespace pls4d::model
