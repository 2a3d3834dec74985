#include "pls4d/core/label_config.hpp"

#include <fstream>
#include <set>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "pls4d/core/error.hpp"
#include "pls4d/core/paths.hpp"

namespace pls4d {
namespace {

constexpr std::uint32_t kMaxRaw = 0xFFFF;

// yaml-cpp keeps duplicate keys as separate pairs and lookups return the first: check by hand.
YAML::Node section(const YAML::Node& root, const std::string& name, const std::string& source) {
  YAML::Node node = root[name];
  if (!node) throw Error(ErrorCode::kConfig, source, "missing section '" + name + "'");
  if (!node.IsMap()) throw Error(ErrorCode::kConfig, source + ": " + name, "section must be a mapping");
  std::set<std::string> seen;
  for (const auto& kv : node) {
    // A null or complex key ("? : x", "[1, 2]: x") would make as<string>() throw yaml-cpp's
    // exception past every caller (fuzz_yaml_label_config).
    if (!kv.first.IsScalar()) throw Error(ErrorCode::kConfig, source + ": " + name, "a key that is not a single id");
    const std::string key = kv.first.Scalar();
    if (!seen.insert(key).second) {
      throw Error(ErrorCode::kConfig, source + ": " + name, "duplicate key " + key);
    }
  }
  return node;
}

template <typename T>
T scalar(const YAML::Node& node, const std::string& where) {
  try {
    return node.as<T>();
  } catch (const YAML::Exception&) {
    // IsDefined first: on an invalid node (a map read as a sequence) IsScalar() throws again.
    throw Error(ErrorCode::kConfig, where,
                "not a valid value: '" + (node.IsDefined() && node.IsScalar() ? node.Scalar() : "<non-scalar>") + "'");
  }
}

std::uint32_t rawKey(const YAML::Node& key, const std::string& where) {
  const auto raw = scalar<long long>(key, where);
  if (raw < 0 || raw > static_cast<long long>(kMaxRaw)) {
    throw Error(ErrorCode::kConfig, where, "raw id " + std::to_string(raw) + " outside 0..65535");
  }
  return static_cast<std::uint32_t>(raw);
}

}  // namespace

LabelConfig LabelConfig::load(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error(ErrorCode::kIo, path, "cannot open label configuration");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse(ss.str(), path);
}

LabelConfig LabelConfig::loadDefault() { return load(configPath("semantic-kitti.yaml")); }

LabelConfig LabelConfig::parse(const std::string& yaml_text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw Error(ErrorCode::kConfig, source, std::string("YAML syntax: ") + e.what());
  }
  if (!root.IsMap()) throw Error(ErrorCode::kConfig, source, "top level must be a mapping");

  LabelConfig cfg;
  cfg.source_ = source;
  const auto labels = section(root, "labels", source);
  const auto colors = section(root, "color_map", source);
  const auto lmap = section(root, "learning_map", source);
  const auto linv = section(root, "learning_map_inv", source);
  const auto lignore = section(root, "learning_ignore", source);

  for (const auto& kv : labels) {
    const std::string where = source + ": labels";
    cfg.names_[rawKey(kv.first, where)] = scalar<std::string>(kv.second, where + "." + kv.first.Scalar());
  }
  auto require_known = [&](std::uint32_t raw, const std::string& where) {
    if (!cfg.names_.count(raw)) throw Error(ErrorCode::kConfig, where, "unknown raw id " + std::to_string(raw) + " (not in 'labels')");
  };
  for (const auto& kv : colors) {
    const std::string where = source + ": color_map." + kv.first.Scalar();
    const auto raw = rawKey(kv.first, where);
    require_known(raw, where);
    if (!kv.second.IsSequence() || kv.second.size() != 3) throw Error(ErrorCode::kConfig, where, "colour must be [b, g, r]");
    std::array<std::uint8_t, 3> bgr{};
    for (std::size_t i = 0; i < 3; ++i) {
      const int v = scalar<int>(kv.second[i], where);
      if (v < 0 || v > 255) throw Error(ErrorCode::kConfig, where, "colour component outside 0..255");
      bgr[i] = static_cast<std::uint8_t>(v);
    }
    cfg.colors_[raw] = bgr;
  }

  int max_learning = -1;
  cfg.lut_.assign(kMaxRaw + 1, kUnknown);
  for (const auto& kv : lmap) {
    const std::string where = source + ": learning_map." + kv.first.Scalar();
    const auto raw = rawKey(kv.first, where);
    require_known(raw, where);
    const int learning = scalar<int>(kv.second, where);
    if (learning < 0 || learning >= kUnknown) throw Error(ErrorCode::kConfig, where, "learning class outside 0..254");
    cfg.lut_[raw] = static_cast<std::uint8_t>(learning);
    max_learning = std::max(max_learning, learning);
  }
  if (max_learning < kLastThing) {
    throw Error(ErrorCode::kConfig, source + ": learning_map", "needs at least classes 0..8 (things are 1..8)");
  }
  const auto num_classes = static_cast<std::size_t>(max_learning + 1);
  cfg.learning_to_raw_.assign(num_classes, 0);
  std::vector<bool> has_inv(num_classes, false);
  for (const auto& kv : linv) {
    const std::string where = source + ": learning_map_inv." + kv.first.Scalar();
    const int learning = scalar<int>(kv.first, where);
    if (learning < 0 || static_cast<std::size_t>(learning) >= num_classes) {
      throw Error(ErrorCode::kConfig, where, "learning class not produced by learning_map");
    }
    const auto raw = rawKey(kv.second, where);
    require_known(raw, where);
    cfg.learning_to_raw_[static_cast<std::size_t>(learning)] = raw;
    has_inv[static_cast<std::size_t>(learning)] = true;
  }
  for (std::size_t c = 0; c < num_classes; ++c) {
    if (!has_inv[c]) throw Error(ErrorCode::kConfig, source + ": learning_map_inv", "class " + std::to_string(c) + " has no entry");
  }
  cfg.ignored_.assign(num_classes, false);
  for (const auto& kv : lignore) {
    const std::string where = source + ": learning_ignore." + kv.first.Scalar();
    const int learning = scalar<int>(kv.first, where);
    if (learning < 0 || static_cast<std::size_t>(learning) >= num_classes) throw Error(ErrorCode::kConfig, where, "unknown learning class");
    cfg.ignored_[static_cast<std::size_t>(learning)] = scalar<bool>(kv.second, where);
  }

  if (root["content"]) {
    const auto content = section(root, "content", source);
    cfg.learning_shares_.assign(num_classes, 0.0);
    for (const auto& kv : content) {
      const std::string where = source + ": content." + kv.first.Scalar();
      const auto raw = rawKey(kv.first, where);
      require_known(raw, where);
      const double share = scalar<double>(kv.second, where);
      if (!(share >= 0.0 && share <= 1.0)) throw Error(ErrorCode::kConfig, where, "share outside 0..1");
      if (cfg.lut_[raw] != kUnknown) cfg.learning_shares_[cfg.lut_[raw]] += share;
    }
  }

  if (const auto split = root["split"]; split && split.IsMap()) {
    for (const auto& kv : split) {
      // A map here (fuzz_yaml_label_config: "valid: {-256: }") iterated as a list gave invalid
      // nodes, whose exception escaped every caller.
      if (!kv.first.IsScalar() || !kv.second.IsSequence()) {
        throw Error(ErrorCode::kConfig, source + ": split", "each split must be a name and a list of sequence numbers");
      }
      std::vector<std::string> seqs;
      for (const auto& s : kv.second) {
        std::string name = std::to_string(scalar<int>(s, source + ": split"));
        if (name.size() < 2) name = "0" + name;
        seqs.push_back(name);
      }
      cfg.splits_[kv.first.Scalar()] = seqs;
    }
  }
  return cfg;
}

int LabelConfig::toLearningChecked(std::uint32_t raw, const std::string& where) const {
  const auto l = toLearning(raw);
  if (l == kUnknown) throw Error(ErrorCode::kConfig, where, "unknown raw semantic id " + std::to_string(raw));
  return l;
}

std::uint32_t LabelConfig::toRaw(int learning) const {
  if (learning < 0 || learning >= numClasses()) {
    throw Error(ErrorCode::kInvalidArgument, source_, "learning class " + std::to_string(learning) + " out of range");
  }
  return learning_to_raw_[static_cast<std::size_t>(learning)];
}

bool LabelConfig::isIgnored(int learning) const {
  return learning < 0 || learning >= numClasses() || ignored_[static_cast<std::size_t>(learning)];
}

const std::string& LabelConfig::rawName(std::uint32_t raw) const {
  static const std::string unknown = "unknown";
  auto it = names_.find(raw);
  return it == names_.end() ? unknown : it->second;
}

const std::string& LabelConfig::className(int learning) const { return rawName(toRaw(learning)); }

std::array<std::uint8_t, 3> LabelConfig::colorBgr(std::uint32_t raw) const {
  auto it = colors_.find(raw);
  return it == colors_.end() ? std::array<std::uint8_t, 3>{0, 0, 0} : it->second;
}

std::vector<std::string> LabelConfig::split(const std::string& name) const {
  auto it = splits_.find(name);
  if (it == splits_.end()) throw Error(ErrorCode::kConfig, source_ + ": split", "no split named '" + name + "'");
  return it->second;
}

}  // namespace pls4d
