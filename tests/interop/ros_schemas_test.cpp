#include "pls4d/interop/ros_schemas.hpp"

#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <utility>

#include <gtest/gtest.h>

namespace pls4d::interop {
namespace {

using Members = std::vector<std::pair<std::string, std::string>>;  // (type, name) in order

// "pkg::msg::dds_::Type_" -> "pkg/Type"; IDL primitives -> ROS 2 .msg primitives.
std::string idlTypeToMsg(const std::string& t) {
  static const std::map<std::string, std::string> primitives{
      {"uint32", "uint32"}, {"int32", "int32"}, {"float", "float32"}, {"double", "float64"},
      {"boolean", "bool"},  {"octet", "uint8"}, {"string", "string"}};
  const auto p = primitives.find(t);
  if (p != primitives.end()) return p->second;
  std::smatch m;
  if (!std::regex_match(t, m, std::regex(R"((\w+)::msg::dds_::(\w+)_)"))) return "?" + t;
  return m[1].str() + "/" + m[2].str();
}

// Every @final struct of idl/labelled_points.idl as "pkg/Type" -> its members in .msg terms.
std::map<std::string, Members> idlStructs() {
  std::ifstream in(std::string(PLS4D_SOURCE_DIR) + "/idl/labelled_points.idl");
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = std::regex_replace(ss.str(), std::regex("//[^\n]*"), "");
  std::map<std::string, Members> out;
  const std::regex module_re(R"(module\s+(\w+)\s*\{\s*module\s+msg)");
  const std::regex struct_re(R"(struct\s+(\w+)_\s*\{([^}]*)\})");
  const std::regex member_re(R"(^\s*(sequence<\s*([\w:]+)\s*>|[\w:]+)\s+(\w+)_(\[(\d+)\])?\s*;)");
  const std::regex piece_re(R"(module\s+\w+\s*\{\s*module\s+msg|struct\s+\w+_\s*\{[^}]*\})");
  std::string package;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), piece_re); it != std::sregex_iterator(); ++it) {
    const std::string piece = it->str();
    std::smatch m;
    if (std::regex_search(piece, m, module_re)) {
      package = m[1];
      continue;
    }
    std::regex_search(piece, m, struct_re);
    const std::string type = package + "/" + m[1].str();
    std::istringstream body(m[2].str());
    Members members;
    for (std::string line; std::getline(body, line);) {
      std::smatch mm;
      if (!std::regex_search(line, mm, member_re)) continue;
      std::string t = mm[2].matched ? idlTypeToMsg(mm[2]) + "[]" : idlTypeToMsg(mm[1]);
      if (mm[5].matched) t += "[" + mm[5].str() + "]";
      members.emplace_back(t, mm[3]);
    }
    out[type] = members;
  }
  return out;
}

// The sections of a ros2msg schema: "" (the main type) and each "MSG: pkg/Type", as members with
// relative type names made absolute within `package` and constants left out.
std::map<std::string, Members> schemaSections(const RosSchema& schema) {
  const std::string main_type = std::regex_replace(schema.name, std::regex("/msg/"), "/");
  std::map<std::string, Members> out;
  std::istringstream in(schema.text);
  std::string section = main_type;
  const std::string separator(80, '=');
  bool expect_msg_line = false;
  for (std::string line; std::getline(in, line);) {
    if (line == separator) {
      expect_msg_line = true;
      continue;
    }
    if (expect_msg_line) {
      EXPECT_EQ(line.rfind("MSG: ", 0), 0u) << "a separator must be followed by 'MSG: pkg/Type', not " << line;
      section = line.substr(5);
      EXPECT_EQ(out.count(section), 0u) << section << " appears twice";
      out[section];
      expect_msg_line = false;
      continue;
    }
    line = line.substr(0, line.find('#'));
    std::istringstream words(line);
    std::string type, name;
    if (!(words >> type >> name) || line.find('=') != std::string::npos) continue;
    const std::string package = section.substr(0, section.find('/'));
    const bool primitive =
        std::regex_match(type, std::regex(R"((bool|string|u?int(8|16|32|64)|float(32|64))(\[\d*\])?)"));
    if (!primitive && type.find('/') == std::string::npos) type = package + "/" + type;
    out[section].emplace_back(type, name);
  }
  return out;
}

TEST(RosSchemasTest, NamesAndEncoding) {
  EXPECT_EQ(pointCloud2Schema().name, "sensor_msgs/msg/PointCloud2");
  EXPECT_EQ(instanceArraySchema().name, "pls4d_msgs/msg/InstanceArray");
  EXPECT_EQ(pointCloud2Schema().encoding, "ros2msg");
  EXPECT_EQ(instanceArraySchema().encoding, "ros2msg");
}

TEST(RosSchemasTest, EverySectionHasTheMembersOfTheIdlInOrder) {
  const auto idl = idlStructs();
  ASSERT_EQ(idl.count("pls4d_msgs/Instance"), 1u) << "idl/labelled_points.idl not found or not parsed";
  std::size_t compared = 0;
  for (const RosSchema* schema : {&pointCloud2Schema(), &instanceArraySchema()}) {
    const auto sections = schemaSections(*schema);
    for (const auto& [type, members] : sections) {
      SCOPED_TRACE(schema->name + " section " + type);
      const auto it = idl.find(type);
      ASSERT_NE(it, idl.end()) << type << " has no struct in the IDL";
      EXPECT_EQ(members, it->second);
      ++compared;
    }
    // Every complex member type has its own section.
    for (const auto& [type, members] : sections)
      for (const auto& [member_type, name] : members)
        if (member_type.find('/') != std::string::npos) {
          const std::string base = member_type.substr(0, member_type.find('['));
          EXPECT_EQ(sections.count(base), 1u) << type << "." << name << ": no section for " << base;
        }
  }
  EXPECT_EQ(compared, 8u);  // PointCloud2, Header, Time, PointField; InstanceArray, Header, Time, Instance
}

TEST(RosSchemasTest, InstanceMembersAreTheIssuesList) {
  const Members expected{{"uint32", "track_id"},     {"uint32", "semantic_id"}, {"uint32", "point_count"},
                         {"float32[3]", "centroid"}, {"float32[3]", "box_min"}, {"float32[3]", "box_max"},
                         {"bool", "has_velocity"},   {"float32[3]", "velocity"}};
  EXPECT_EQ(schemaSections(instanceArraySchema()).at("pls4d_msgs/Instance"), expected);
  const Members array{{"std_msgs/Header", "header"},
                      {"string", "sequence_id"},
                      {"uint32", "frame"},
                      {"pls4d_msgs/Instance[]", "instances"}};
  EXPECT_EQ(schemaSections(instanceArraySchema()).at("pls4d_msgs/InstanceArray"), array);
}

}  // namespace
}  // namespace pls4d::interop
