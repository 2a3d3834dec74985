#pragma once
#include <set>
#include <string>

#include <yaml-cpp/yaml.h>

#include "pls4d/core/error.hpp"

namespace pls4d::yaml {

// Reads one mapping of an options file: every field must be present (the YAML is the single
// source of values) and unknown keys are errors (catches typos). Errors name file and key.
class YamlSection {
 public:
  YamlSection(const YAML::Node& node, std::string where) : node_(node), where_(std::move(where)) {
    if (!node_ || !node_.IsMap()) throw Error(ErrorCode::kConfig, where_, "missing or not a mapping");
  }

  template <typename T>
  T get(const std::string& key) {
    used_.insert(key);
    const YAML::Node value = node_[key];
    if (!value) throw Error(ErrorCode::kConfig, where_ + "." + key, "missing");
    try {
      return value.as<T>();
    } catch (const YAML::Exception&) {
      throw Error(ErrorCode::kConfig, where_ + "." + key,
                  "not a valid value: '" + (value.IsScalar() ? value.Scalar() : "<non-scalar>") + "'");
    }
  }

  // Call after the last get(): rejects keys nobody asked for.
  void rejectUnknown() const {
    for (const auto& kv : node_) {
      const auto key = kv.first.as<std::string>();
      if (!used_.count(key)) throw Error(ErrorCode::kConfig, where_ + "." + key, "unknown key");
    }
  }

  const std::string& where() const { return where_; }

 private:
  YAML::Node node_;
  std::string where_;
  std::set<std::string> used_;
};

inline YAML::Node parseYaml(const std::string& text, const std::string& source) {
  try {
    YAML::Node root = YAML::Load(text);
    if (!root.IsMap()) throw Error(ErrorCode::kConfig, source, "top level must be a mapping");
    return root;
  } catch (const YAML::Exception& e) {
    throw Error(ErrorCode::kConfig, source, std::string("YAML syntax: ") + e.what());
  }
}

}  // namespace pls4d::yaml
