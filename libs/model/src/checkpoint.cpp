#include "pls4d/model/checkpoint.hpp"

#include <sys/resource.h>

#include <cstring>

#include <filesystem>
#include <fstream>
#include <vector>

#include <caffe2/serialize/inline_container.h>
#include <torch/csrc/jit/serialization/import_read.h>
#include <spdlog/spdlog.h>
#include <torch/serialize.h>

#include "child_process_read.hpp"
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

// The file's records, by name (format 2: one pickled str -> IValue dict, as torch.save writes).
// Format 1 was a TorchScript module archive (torch::serialize::OutputArchive): reading one runs
// LibTorch 1.13's TorchScript importer, and a crafted file crashed it (SEGV in
// ScriptTypeParser::parseClassConstant, fuzz_checkpoint). The unpickler alone imports no code: a
// record naming a type is an exception. The archive is read from the file, not through
// torch::pickle_load(bytes): 1.13's in-memory reader copies whatever range the zip directory
// names without checking it against the buffer (SEGV in memcpy under mz_zip_reader_init,
// fuzz_checkpoint), where the file reader returns a short read and miniz reports an error.
// Whether a file that did not unpickle is a format-1 checkpoint: a TorchScript archive, whose
// records are stored uncompressed, holding the tag and a constants.pkl entry.
bool isFormatOne(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string head(1 << 20, '\0');  // the tag and the entry names sit in the first kilobytes
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  return head.find(kTag) != std::string::npos && head.find("constants.pkl") != std::string::npos;
}

// While alive (the reading of one checkpoint), caps the process's address space at what it uses
// now plus `headroom`: LibTorch 1.13's unpickler sizes its memo table by an index the file states
// (10.7 GB asked for by a 15 kB file, fuzz_checkpoint), and such an allocation now fails as
// std::bad_alloc inside the reader instead of taking the machine's memory. Process-wide, so it is
// held only around the read, which every binary does before it starts other work.
class AddressSpaceCap {
 public:
  explicit AddressSpaceCap(std::size_t headroom) {
    if (getrlimit(RLIMIT_AS, &previous_) != 0) return;
    std::ifstream status("/proc/self/status");
    std::size_t vm_kb = 0;
    for (std::string line; std::getline(status, line);) {
      if (line.rfind("VmSize:", 0) == 0) vm_kb = std::stoull(line.substr(7));
    }
    if (vm_kb == 0) return;
    rlimit capped = previous_;
    const rlim_t want = static_cast<rlim_t>(vm_kb) * 1024 + static_cast<rlim_t>(headroom);
    if (previous_.rlim_cur != RLIM_INFINITY && previous_.rlim_cur <= want) return;  // already tighter
    capped.rlim_cur = want;
    active_ = setrlimit(RLIMIT_AS, &capped) == 0;
  }
  ~AddressSpaceCap() {
    if (active_) setrlimit(RLIMIT_AS, &previous_);
  }
  AddressSpaceCap(const AddressSpaceCap&) = delete;
  AddressSpaceCap& operator=(const AddressSpaceCap&) = delete;

 private:
  rlimit previous_{};
  bool active_ = false;
};

c10::IValue unpickle(const std::string& path, std::size_t headroom) {
  const AddressSpaceCap cap(headroom);
  caffe2::serialize::PyTorchStreamReader reader{path};
  return torch::jit::readArchiveAndTensors("data", "", "", c10::nullopt, c10::nullopt, c10::nullopt, reader);
}

c10::impl::GenericDict readRecords(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw Error(ErrorCode::kIo, path, "checkpoint file not found");
  const auto file_size = std::filesystem::file_size(path, ec);
  if (ec) throw Error(ErrorCode::kIo, path, "cannot read checkpoint: " + ec.message());
  // Room for the records (stored uncompressed, so at most the file) and the tensors built.
  const std::size_t headroom = (std::size_t{1} << 30) + 4 * static_cast<std::size_t>(file_size);
  c10::IValue root;
  try {
    root = unpickle(path, headroom);
  } catch (const std::exception&) {  // c10::Error, and whatever else the unpickler throws
    if (isFormatOne(path)) {
      throw Error(ErrorCode::kModel, path,
                  "a pls4d checkpoint of format 1 (a TorchScript archive); this build reads format " +
                      std::to_string(kCheckpointFormatVersion) + " only (libs/model/README.md, Checkpoints)");
    }
    throw Error(ErrorCode::kModel, path, "not a readable checkpoint archive");
  }
  if (!root.isGenericDict()) throw Error(ErrorCode::kModel, path, "not a pls4d checkpoint (not a dict of records)");
  return root.toGenericDict();
}

c10::IValue record(const c10::impl::GenericDict& records, const std::string& name) {
  for (const auto& kv : records) {
    if (kv.key().isString() && kv.key().toStringRef() == name) return kv.value();
  }
  return c10::IValue();
}

Stored readStoredHere(const std::string& path) {
  const auto records = readRecords(path);
  const auto tag = record(records, "tag");
  if (!tag.isString() || tag.toStringRef() != kTag) {
    throw Error(ErrorCode::kModel, path, "not a pls4d checkpoint (no '" + std::string(kTag) + "' tag)");
  }
  const auto version = record(records, "format_version");
  if (!version.isInt() || version.toInt() != kCheckpointFormatVersion) {
    throw Error(ErrorCode::kModel, path + ": format_version",
                "unsupported checkpoint format (this build reads version " + std::to_string(kCheckpointFormatVersion) + ")");
  }
  const auto yaml = record(records, "architecture_yaml");
  if (!yaml.isString()) throw Error(ErrorCode::kModel, path + ": architecture_yaml", "missing");
  const auto tensors = record(records, "parameters");
  if (!tensors.isGenericDict()) throw Error(ErrorCode::kModel, path + ": parameters", "missing");
  Stored s;
  s.info.architecture = parseArchitecture(yaml.toStringRef(), path + " (stored architecture)");
  const auto meta = record(records, "metadata");
  if (meta.isString()) s.info.metadata = meta.toStringRef();
  // The typed view checks the dict's declared types, not its values: a None under a name
  // declared Tensor made the first access throw c10::Error past every caller (fuzz_checkpoint).
  for (const auto& kv : tensors.toGenericDict()) {
    if (!kv.key().isString()) throw Error(ErrorCode::kModel, path + ": parameters", "a key that is not a name");
    if (!kv.value().isTensor() || !kv.value().toTensor().defined())
      throw Error(ErrorCode::kModel, path + ": parameters[" + kv.key().toStringRef() + "]", "not a tensor");
  }
  try {
    s.tensors = c10::impl::toTypedDict<std::string, at::Tensor>(tensors.toGenericDict());
  } catch (const c10::Error&) {  // a dict of other types
    throw Error(ErrorCode::kModel, path + ": parameters", "not a dict of tensors by name");
  }
  return s;
}

// Stored, as the child process hands it over: texts and tensors (dtype, shape, contiguous bytes).
class Encoder {
 public:
  template <typename T>
  void put(T v) {
    out_.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  void text(const std::string& s) {
    put<std::uint64_t>(s.size());
    out_ += s;
  }
  void bytes(const void* p, std::size_t n) { out_.append(static_cast<const char*>(p), n); }
  std::string take() { return std::move(out_); }

 private:
  std::string out_;
};

class Decoder {
 public:
  Decoder(const std::string& in, std::string where) : in_(in), where_(std::move(where)) {}
  template <typename T>
  T take() {
    T v{};
    std::memcpy(&v, need(sizeof v), sizeof v);
    return v;
  }
  std::string text() {
    const auto n = take<std::uint64_t>();
    return std::string(need(n), n);
  }
  const char* need(std::size_t n) {
    if (in_.size() - at_ < n) throw Error(ErrorCode::kModel, where_, "the reader's answer is cut short");
    const char* p = in_.data() + at_;
    at_ += n;
    return p;
  }
  bool done() const { return at_ == in_.size(); }

 private:
  const std::string& in_;
  std::string where_;
  std::size_t at_ = 0;
};

std::string encodeStored(const std::string& path, const Stored& s) {
  Encoder e;
  e.text(s.info.architecture.yaml_text);
  e.text(s.info.metadata);
  e.put<std::uint64_t>(s.tensors.size());
  for (const auto& kv : s.tensors) {
    at::Tensor t;
    try {
      t = kv.value().contiguous();
    } catch (const c10::Error&) {  // e.g. strides that leave the storage
      throw Error(ErrorCode::kModel, path + ": parameters[" + kv.key() + "]", "stored tensor cannot be read");
    }
    e.text(kv.key());
    e.put<std::int32_t>(static_cast<std::int32_t>(t.scalar_type()));
    e.put<std::uint64_t>(static_cast<std::uint64_t>(t.dim()));
    for (const auto d : t.sizes()) e.put<std::int64_t>(d);
    const std::size_t n = static_cast<std::size_t>(t.numel()) * t.element_size();
    e.put<std::uint64_t>(n);
    e.bytes(t.data_ptr(), n);
  }
  return e.take();
}

Stored decodeStored(const std::string& bytes, const std::string& path) {
  Decoder d(bytes, path);
  Stored s;
  s.info.architecture = parseArchitecture(d.text(), path + " (stored architecture)");
  s.info.metadata = d.text();
  const auto count = d.take<std::uint64_t>();
  for (std::uint64_t i = 0; i < count; ++i) {
    const std::string name = d.text();
    const auto type = static_cast<c10::ScalarType>(d.take<std::int32_t>());
    switch (type) {
      case c10::ScalarType::Byte: case c10::ScalarType::Char: case c10::ScalarType::Short:
      case c10::ScalarType::Int: case c10::ScalarType::Long: case c10::ScalarType::Half:
      case c10::ScalarType::Float: case c10::ScalarType::Double: case c10::ScalarType::Bool:
      case c10::ScalarType::BFloat16:
        break;
      default:
        throw Error(ErrorCode::kModel, path + ": parameters[" + name + "]", "not a tensor of numbers");
    }
    const auto dims = d.take<std::uint64_t>();
    if (dims > 16) throw Error(ErrorCode::kModel, path + ": parameters[" + name + "]", "more than 16 dimensions");
    std::vector<std::int64_t> sizes(dims);
    for (auto& v : sizes) v = d.take<std::int64_t>();
    const auto n = d.take<std::uint64_t>();
    const char* data = d.need(n);  // bounds the sizes below: their product is checked against n
    std::uint64_t numel = 1;
    for (const auto v : sizes) {
      if (v < 0 || (v > 0 && numel > n / static_cast<std::uint64_t>(v)))
        throw Error(ErrorCode::kModel, path + ": parameters[" + name + "]", "a shape its bytes do not fill");
      numel *= static_cast<std::uint64_t>(v);
    }
    at::Tensor t = torch::empty(sizes, torch::dtype(type));
    if (numel * t.element_size() != n)
      throw Error(ErrorCode::kModel, path + ": parameters[" + name + "]", "a shape its bytes do not fill");
    // An empty tensor has no storage (data_ptr() is null), and memcpy to null is undefined even
    // for 0 bytes (fuzz_checkpoint, UBSan).
    if (n > 0) std::memcpy(t.data_ptr(), data, n);
    s.tensors.insert(name, t);
  }
  if (!d.done()) throw Error(ErrorCode::kModel, path, "the reader's answer has bytes left over");
  return s;
}

// LibTorch 1.13's unpickler is not memory-safe on a crafted file (fuzz_checkpoint: Unpickler::run
// read a wild address, SEGV, after 600k inputs). The file is read in a child process, which hands
// back plain texts and tensor bytes; this process never runs the unpickler on it.
Stored readStored(const std::string& path) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  // Parameters come from the file's storages; 1 GB of room as in the child's own cap.
  const std::size_t max_bytes = (std::size_t{1} << 30) + 4 * (ec ? 0 : static_cast<std::size_t>(size));
  const std::string bytes =
      detail::runInChild([&] { return encodeStored(path, readStoredHere(path)); }, max_bytes, path);
  return decodeStored(bytes, path);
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
  for (auto& [name, tensor] : state) {
    try {
      tensor.copy_(s.tensors.at(name));
    } catch (const c10::Error&) {  // e.g. a stored tensor whose strides leave its storage
      throw Error(ErrorCode::kModel, path + ": " + name, "stored tensor cannot be read");
    }
  }
}

std::string inputNames(const Architecture& a) {
  std::string names;
  for (const auto f : a.inputs) names += (names.empty() ? "" : ", ") + std::string(toString(f));
  return names;
}

}  // namespace

void saveCheckpoint(const std::string& path, PanopticNet& net, const std::string& metadata) {
  if (net->folded())
    throw Error(ErrorCode::kInvalidArgument, path, "the network's BatchNorm is folded into its weights (inference only): not saved");
  c10::Dict<std::string, at::Tensor> tensors;
  for (const auto& [name, tensor] : stateOf(*net)) tensors.insert(name, tensor.detach().cpu().clone());
  c10::impl::GenericDict records(c10::StringType::get(), c10::AnyType::get());
  records.insert(std::string("tag"), std::string(kTag));
  records.insert(std::string("format_version"), static_cast<int64_t>(kCheckpointFormatVersion));
  records.insert(std::string("architecture_yaml"), net->architecture().yaml_text);
  records.insert(std::string("metadata"), metadata);
  records.insert(std::string("parameters"), c10::IValue(tensors));
  std::vector<char> bytes;
  try {
    bytes = torch::pickle_save(c10::IValue(records));
  } catch (const c10::Error&) {
    throw Error(ErrorCode::kIo, path, "cannot serialise checkpoint");
  }
  // Write then rename, so that a crash mid-save never leaves a truncated checkpoint behind.
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.close();
    if (!out) {
      std::error_code ignored;
      std::filesystem::remove(tmp, ignored);
      throw Error(ErrorCode::kIo, path, "cannot write checkpoint");
    }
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

namespace {

// The first block's kernel weights [K, in, out] take the stored inputs' columns; the new inputs'
// start at 0, so the network computes what the stored one did until it learns them.
void widenInputs(Stored& s, PanopticNet& net, int old_in, int new_in) {
  torch::NoGradGuard no_grad;
  for (const auto& [name, tensor] : stateOf(*net)) {
    const auto it = s.tensors.find(name);
    if (it == s.tensors.end()) continue;
    const auto stored = it->value();
    if (stored.sizes() == tensor.sizes() || stored.dim() != 3 || tensor.dim() != 3 || stored.size(1) != old_in ||
        tensor.size(1) != new_in || stored.size(0) != tensor.size(0) || stored.size(2) != tensor.size(2))
      continue;
    auto wide = torch::zeros_like(tensor);
    wide.slice(1, 0, old_in).copy_(stored);
    s.tensors.insert_or_assign(name, wide);
  }
}

// The kernel points are the only lengths the state holds (in metres, from each level's grid).
void rescaleKernelPoints(Stored& s, double ratio) {
  static const std::string kSuffix = "kernel_points";
  std::vector<std::pair<std::string, torch::Tensor>> scaled;
  for (const auto& kv : s.tensors) {
    const auto& name = kv.key();
    if (name.size() >= kSuffix.size() && name.compare(name.size() - kSuffix.size(), kSuffix.size(), kSuffix) == 0)
      scaled.emplace_back(name, kv.value() * ratio);
  }
  for (auto& [name, t] : scaled) s.tensors.insert_or_assign(name, t);
}

}  // namespace

void loadCheckpointInto(const std::string& path, PanopticNet& net, CheckpointInfo* info, bool fine_tuning) {
  auto s = readStored(path);
  const auto& stored = s.info.architecture;
  const auto& target = net->architecture();
  // Fine-tuning names what still differs once the grid and the appended inputs are allowed.
  const auto diff = fine_tuning ? fineTuneDifference(stored, target) : firstDifference(stored, target);
  if (fine_tuning && diff.empty()) {
    if (stored.in_features != target.in_features) {
      widenInputs(s, net, stored.in_features, target.in_features);
      spdlog::info("{}: inputs [{}] widened to the network's [{}], the new ones' weights 0", path, inputNames(stored),
                   inputNames(target));
    }
    if (stored.first_grid != target.first_grid) {
      rescaleKernelPoints(s, target.first_grid / stored.first_grid);
      spdlog::info("{}: trained on a {} m level 0, starts the network's {} m one", path, stored.first_grid,
                   target.first_grid);
    }
  } else if (!diff.empty()) {
    throw Error(ErrorCode::kMismatch, path + ": architecture." + diff,
                "checkpoint was trained with another value than the configured network (" + target.source + ")");
  }
  loadState(path, s, net);
  if (info) *info = s.info;
}

}  // namespace pls4d::model
