#pragma once
// Strict reading of one YAML mapping into an options struct: every field is checked for type
// and range, unknown and duplicate keys are errors (a typo must not silently fall back to a
// default), and every error names the file and the field.
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "pls4d/core/error.hpp"

namespace pls4d::model::detail {

inline std::string readTextFile(const std::string& path, const std::string& what) {
  std::ifstream in(path);
  if (!in) throw Error(ErrorCode::kIo, path, "cannot open " + what);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline YAML::Node parseYaml(const std::string& text, const std::string& source) {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw Error(ErrorCode::kConfig, source, std::string("YAML syntax error: ") + e.what());
  }
}

class Fields {
 public:
  // `node` must be a mapping named `path` (e.g. "architecture") inside `source`.
  Fields(const YAML::Node& node, std::string source, std::string path)
      : node_(node), source_(std::move(source)), path_(std::move(path)) {
    if (!node_ || !node_.IsMap()) throw Error(ErrorCode::kConfig, where(""), "missing or not a mapping");
    std::set<std::string> seen;
    for (const auto& kv : node_) {
      const auto key = kv.first.as<std::string>();
      if (!seen.insert(key).second) throw Error(ErrorCode::kConfig, where(key), "duplicate key");
      keys_.insert(key);
    }
  }

  std::string where(const std::string& key) const {
    return source_ + ": " + path_ + (key.empty() ? "" : "." + key);
  }

  // Reads `key` into `value` when present (the struct's default otherwise... only for
  // optional fields; required ones use `required`).
  template <typename T>
  void optional(const std::string& key, T& value) {
    if (!node_[key]) return;
    value = as<T>(node_[key], key);
    used_.insert(key);
  }
  template <typename T>
  void required(const std::string& key, T& value) {
    if (!node_[key]) throw Error(ErrorCode::kConfig, where(key), "required field missing");
    optional(key, value);
  }
  YAML::Node child(const std::string& key) {
    used_.insert(key);
    return node_[key];
  }

  template <typename T>
  void positive(const std::string& key, T value) const {
    if (!(value > T(0))) throw Error(ErrorCode::kConfig, where(key), "must be > 0");
  }
  template <typename T>
  void inRange(const std::string& key, T value, T lo, T hi) const {
    if (!(value >= lo && value <= hi)) {
      throw Error(ErrorCode::kConfig, where(key),
                  "must lie in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    }
  }

  // Call last: keys that no field read are typos.
  void rejectUnknown() const {
    for (const auto& k : keys_)
      if (!used_.count(k)) throw Error(ErrorCode::kConfig, where(k), "unknown field");
  }

 private:
  template <typename T>
  T as(const YAML::Node& n, const std::string& key) const {
    try {
      return n.as<T>();
    } catch (const YAML::Exception&) {
      throw Error(ErrorCode::kConfig, where(key), "not a valid value");
    }
  }

  YAML::Node node_;
  std::string source_;
  std::string path_;
  std::set<std::string> keys_;
  std::set<std::string> used_;
};

}  // namespace pls4d::model::detail
