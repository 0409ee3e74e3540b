#include "tactigrasp/core/schema.hpp"

#include <cstdio>
#include <filesystem>
#include <string>

namespace tg::schema_detail {

nlohmann::json person_unit_json(double value) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.15g", value);
  return nlohmann::json(std::stod(buf));
}

std::string path_relative_to(const YamlNode& node) {
  const std::filesystem::path p = node.as<std::string>("a path");
  if (p.is_absolute()) return p.string();
  return (std::filesystem::path(node.file()).parent_path() / p).lexically_normal().string();
}

YamlNode set_value_node(const std::string& key, const std::string& value) {
  const YamlNode doc = load_yaml_string(value, "--set " + key);
  // A scalar is re-made without its position: a one-line value has no line to name.
  const YAML::Node node = doc.raw().IsScalar() ? YAML::Node(doc.raw().Scalar()) : doc.raw();
  return YamlNode(node, "--set", key);
}

YamlNode json_node(const nlohmann::json& j, const std::string& name) {
  return load_yaml_string(j.dump(), name);
}

std::string join(const std::vector<std::string>& keys) {
  std::string out;
  for (const auto& k : keys) out += (out.empty() ? "" : ", ") + k;
  return out;
}

std::string markdown_row(const std::string& key, const std::string& type, const std::string& unit,
                         const nlohmann::json* default_value, const std::string& doc) {
  std::string row = "| `";
  row += key;
  row += "` | ";
  row += type;
  row += " | ";
  row += unit;
  row += " | ";
  if (default_value) {
    row += '`';
    row += default_value->dump();
    row += '`';
  }
  row += " | ";
  for (char c : doc) {
    if (c == '|') row += '\\';
    row += c;
  }
  row += " |\n";
  return row;
}

}  // namespace tg::schema_detail
