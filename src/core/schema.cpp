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

namespace {
bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() > suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}
}  // namespace

std::pair<std::string, double> alias_of(const std::string& key, Unit u) {
  const std::string symbol = u.symbol;
  if (symbol == "deg" || symbol == "mm") {
    const std::string suffix = "_" + symbol;
    if (!ends_with(key, suffix)) throw Error("schema: key '" + key + "' is in " + symbol + ": it must end in " + suffix);
    return {key.substr(0, key.size() - suffix.size()), 1.0};
  }
  if (symbol == "rad") return {key + "_deg", unit::deg.to_si};
  if (symbol == "m") return {key + "_mm", unit::mm.to_si};
  return {"", 1.0};
}

std::string other_unit(const std::string& symbol) {
  if (symbol == "deg") return "rad";
  if (symbol == "rad") return "deg";
  if (symbol == "mm") return "m";
  if (symbol == "m") return "mm";
  return "";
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
