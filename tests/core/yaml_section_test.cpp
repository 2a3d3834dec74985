#include "pls4d/core/yaml_section.hpp"

#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace pls4d::yaml {
namespace {

// Runs `read` on the parsed text and returns the Error it throws (fails the test if none).
template <typename F>
Error errorOf(const std::string& text, F read) {
  try {
    const YAML::Node root = parseYaml(text, "f.yaml");
    read(root);
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kConfig) << e.what();
    return e;
  }
  ADD_FAILURE() << "no error for: " << text;
  return Error(ErrorCode::kConfig, "", "");
}

TEST(YamlSectionTest, ReadsRequiredAndOptionalFields) {
  const YAML::Node root = parseYaml("s: {a: 3, b: [1, 2]}\n", "f.yaml");
  YamlSection s(root["s"], "f.yaml: s");
  EXPECT_EQ(s.get<int>("a"), 3);
  EXPECT_EQ(s.get<std::vector<int>>("b"), (std::vector<int>{1, 2}));
  EXPECT_DOUBLE_EQ(s.get("absent", 0.25), 0.25);
  EXPECT_NO_THROW(s.rejectUnknown());
}

TEST(YamlSectionTest, AnOptionalFieldThatIsPresentIsChecked) {
  const auto e = errorOf("s: {a: wide}\n", [](const YAML::Node& root) {
    YamlSection s(root["s"], "f.yaml: s");
    s.get("a", 1);
  });
  EXPECT_EQ(e.where(), "f.yaml: s.a");
  EXPECT_NE(e.message().find("'wide'"), std::string::npos) << e.what();
}

TEST(YamlSectionTest, MissingUnknownAndDuplicateKeysAreNamed) {
  EXPECT_EQ(
      errorOf("s: {a: 1}\n", [](const YAML::Node& root) { YamlSection(root["s"], "f.yaml: s").get<int>("b"); }).where(),
      "f.yaml: s.b");
  EXPECT_EQ(errorOf("s: {a: 1, typo: 2}\n",
                    [](const YAML::Node& root) {
                      YamlSection s(root["s"], "f.yaml: s");
                      s.get<int>("a");
                      s.rejectUnknown();
                    })
                .where(),
            "f.yaml: s.typo");
  // yaml-cpp itself accepts a repeated key and returns the first value.
  const auto dup = errorOf("s: {a: 1, a: 2}\n", [](const YAML::Node& root) { YamlSection(root["s"], "f.yaml: s"); });
  EXPECT_EQ(dup.where(), "f.yaml: s.a");
  EXPECT_EQ(dup.message(), "duplicate key");
}

TEST(YamlSectionTest, TopLevelAndNestedSectionsNameTheirKeys) {
  const YAML::Node root = parseYaml("outer: {inner: {x: 1}}\nextra: 2\n", "f.yaml");
  auto top = YamlSection::topLevel(root, "f.yaml");
  auto outer = top.section("outer");
  auto inner = outer.section("inner");
  EXPECT_EQ(inner.where(), "f.yaml: outer.inner");
  EXPECT_EQ(inner.where("x"), "f.yaml: outer.inner.x");
  try {
    top.rejectUnknown();
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.where(), "f.yaml: extra");
  }
  EXPECT_EQ(
      errorOf("a: 1\n", [](const YAML::Node& root) { YamlSection::topLevel(root, "f.yaml").section("s"); }).where(),
      "f.yaml: s");
  EXPECT_EQ(errorOf("a: 1\na: 2\n", [](const YAML::Node& root) { YamlSection::topLevel(root, "f.yaml"); }).where(),
            "f.yaml: a");
}

TEST(YamlSectionTest, RangeChecksNameFieldBoundsAndValue) {
  const YAML::Node root = parseYaml("s: {a: 1}\n", "f.yaml");
  const YamlSection s(root["s"], "f.yaml: s");
  EXPECT_NO_THROW(s.inRange("m", 0.5, 0.0, 1.0));
  EXPECT_NO_THROW(s.inRange("m", 1.0, 0.0, 1.0));
  EXPECT_NO_THROW(s.positive("g", 1e-9));
  try {
    s.inRange("m", 0.99995, 0.0, 0.9999);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.where(), "f.yaml: s.m");
    EXPECT_EQ(e.message(), "must lie in [0, 0.9999], got 0.99995");
  }
  EXPECT_THROW(s.inRange("n", 0, 1, 64), Error);
  EXPECT_THROW(s.inRange("n", std::nan(""), 0.0, 1.0), Error);
  EXPECT_THROW(s.positive("g", 0.0), Error);
  EXPECT_THROW(s.positive("g", std::nan("")), Error);
}

TEST(YamlSectionTest, SyntaxErrorsAndNonMappingsNameTheSource) {
  EXPECT_EQ(errorOf("s: [1, 2", [](const YAML::Node&) {}).where(), "f.yaml");
  EXPECT_EQ(errorOf("- 1\n- 2\n", [](const YAML::Node&) {}).where(), "f.yaml");
  EXPECT_EQ(errorOf("s: 3\n", [](const YAML::Node& root) { YamlSection(root["s"], "f.yaml: s"); }).where(),
            "f.yaml: s");
}

}  // namespace
}  // namespace pls4d::yaml
