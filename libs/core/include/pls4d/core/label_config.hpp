#pragma once
#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace pls4d {

// The dev kit's label configuration (config/semantic-kitti.yaml): raw SemanticKITTI ids,
// their colours, and the map to the learning classes 0..C-1 (0 = ignored).
// Learning classes 1..8 are things, the rest stuff.
class LabelConfig {
 public:
  static constexpr std::uint8_t kUnknown = 255;  // raw id absent from learning_map
  static constexpr int kFirstThing = 1;
  static constexpr int kLastThing = 8;

  // Throws pls4d::Error (kIo, kConfig) naming the file and the section/key at fault.
  static LabelConfig load(const std::string& path);
  // Parses YAML text; `source` names it in errors.
  static LabelConfig parse(const std::string& yaml_text, const std::string& source);
  // config/semantic-kitti.yaml from defaultConfigDir().
  static LabelConfig loadDefault();

  // Number of learning classes including 0 (20 for SemanticKITTI).
  int numClasses() const { return static_cast<int>(learning_to_raw_.size()); }
  // Learning class of a raw id, or kUnknown.
  std::uint8_t toLearning(std::uint32_t raw) const { return raw < lut_.size() ? lut_[raw] : kUnknown; }
  // As toLearning but throws kConfig naming `where` for unknown ids.
  int toLearningChecked(std::uint32_t raw, const std::string& where) const;
  // 65536-entry lookup table raw -> learning (kUnknown where unmapped), for hot loops.
  const std::vector<std::uint8_t>& learningLut() const { return lut_; }
  std::uint32_t toRaw(int learning) const;
  bool isKnownRaw(std::uint32_t raw) const { return names_.count(raw) > 0; }
  bool isThing(int learning) const { return learning >= kFirstThing && learning <= kLastThing; }
  bool isIgnored(int learning) const;
  const std::string& rawName(std::uint32_t raw) const;
  const std::string& className(int learning) const;
  // BGR as in the dev kit; black for unknown ids.
  std::array<std::uint8_t, 3> colorBgr(std::uint32_t raw) const;
  // Sequence names of a split ("train", "valid", "test"), zero-padded to two digits.
  std::vector<std::string> split(const std::string& name) const;
  // Share of the points in each learning class (index 0..numClasses()-1), summed over the raw
  // ids of the optional `content` section (the dev kit's point shares of all of SemanticKITTI);
  // empty when the file has none.
  const std::vector<double>& learningShares() const { return learning_shares_; }
  const std::string& source() const { return source_; }

 private:
  std::string source_;
  std::map<std::uint32_t, std::string> names_;
  std::map<std::uint32_t, std::array<std::uint8_t, 3>> colors_;
  std::vector<std::uint8_t> lut_;
  std::vector<std::uint32_t> learning_to_raw_;
  std::vector<bool> ignored_;
  std::map<std::string, std::vector<std::string>> splits_;
  std::vector<double> learning_shares_;
};

}  // namespace pls4d
