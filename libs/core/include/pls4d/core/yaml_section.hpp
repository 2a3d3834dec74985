#pragma once
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include <yaml-cpp/yaml.h>

#include "pls4d/core/error.hpp"

namespace pls4d::yaml {

// Reads one mapping of an options file: a field is present unless it is read with a fallback
// (the YAML is the single source of values), unknown and duplicate keys are errors (catches
// typos). Errors name file and key.
class YamlSection {
 public:
  // A section; `name` says where it is ("<file>: <section>"), its keys are "<name>.<key>".
  YamlSection(const YAML::Node& node, std::string name) : YamlSection(node, std::move(name), ".") {}
  // The file's top level (from parseYaml); its keys are "<source>: <key>".
  static YamlSection topLevel(const YAML::Node& root, const std::string& source) {
    return YamlSection(root, source, ": ");
  }

  template <typename T>
  T get(const std::string& key) {
    used_.insert(key);
    const YAML::Node value = node_[key];
    if (!value) throw Error(ErrorCode::kConfig, where(key), "missing");
    try {
      return value.as<T>();
    } catch (const YAML::Exception&) {
      throw Error(ErrorCode::kConfig, where(key),
                  "not a valid value: '" + (value.IsScalar() ? value.Scalar() : "<non-scalar>") + "'");
    }
  }
  // An optional field: `fallback` when the key is absent; a present value is checked as by get().
  template <typename T>
  T get(const std::string& key, T fallback) {
    if (!node_[key]) {
      used_.insert(key);
      return fallback;
    }
    return get<T>(key);
  }
  // The mapping under `key`, as a section named after it.
  YamlSection section(const std::string& key) { return YamlSection(get<YAML::Node>(key), where(key), "."); }

  // Range checks of a value read from `key`; the error names the field and the bound.
  template <typename T>
  void positive(const std::string& key, T value) const {
    if (!(value > T(0))) throw Error(ErrorCode::kConfig, where(key), "must be > 0");
  }
  template <typename T>
  void inRange(const std::string& key, T value, T lo, T hi) const {
    if (value >= lo && value <= hi) return;  // written so that NaN fails
    std::ostringstream range;
    range << "must lie in [" << lo << ", " << hi << "], got " << value;
    throw Error(ErrorCode::kConfig, where(key), range.str());
  }

  // Call after the last get(): rejects keys nobody asked for.
  void rejectUnknown() const {
    for (const auto& kv : node_) {
      const auto key = kv.first.Scalar();
      if (!used_.count(key)) throw Error(ErrorCode::kConfig, where(key), "unknown key");
    }
  }

  const std::string& where() const { return where_; }
  std::string where(const std::string& key) const { return where_ + separator_ + key; }

 private:
  YamlSection(const YAML::Node& node, std::string name, std::string separator)
      : node_(node), where_(std::move(name)), separator_(std::move(separator)) {
    if (!node_ || !node_.IsMap()) throw Error(ErrorCode::kConfig, where_, "missing or not a mapping");
    // yaml-cpp keeps both entries of a repeated key and node[key] returns the first: an error here.
    std::set<std::string> seen;
    for (const auto& kv : node_) {
      if (!kv.first.IsScalar()) throw Error(ErrorCode::kConfig, where_, "keys must be scalars");
      const std::string& key = kv.first.Scalar();
      if (!seen.insert(key).second) throw Error(ErrorCode::kConfig, where(key), "duplicate key");
    }
  }

  YAML::Node node_;
  std::string where_;
  std::string separator_;
  std::set<std::string> used_;
};

// The file's top-level mapping; with empty_is_map, a file without content (empty or only
// comments) reads as an empty mapping (for files whose every key has a default).
inline YAML::Node parseYaml(const std::string& text, const std::string& source, bool empty_is_map = false) {
  try {
    YAML::Node root = YAML::Load(text);
    if (empty_is_map && root.IsNull()) return YAML::Node(YAML::NodeType::Map);
    if (!root.IsMap()) throw Error(ErrorCode::kConfig, source, "top level must be a mapping");
    return root;
  } catch (const YAML::Exception& e) {
    throw Error(ErrorCode::kConfig, source, std::string("YAML syntax: ") + e.what());
  }
}

// parseYaml of a file's content; Error(kIo) naming the file when it cannot be read ("cannot
// open <what>").
inline YAML::Node loadYamlFile(const std::string& path, const std::string& what, bool empty_is_map = false) {
  std::ifstream in(path);
  if (!in) throw Error(ErrorCode::kIo, path, "cannot open " + what);
  std::stringstream text;
  text << in.rdbuf();
  return parseYaml(text.str(), path, empty_is_map);
}

}  // namespace pls4d::yaml
