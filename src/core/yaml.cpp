#include "tactigrasp/core/yaml.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

namespace tg {

YamlNode YamlNode::operator[](const std::string& key) const {
  if (!node_.IsMap()) fail("expected a map with the field '" + key + "'");
  YAML::Node child = node_[key];
  const std::string child_path = path_.empty() ? key : path_ + "." + key;
  if (!child.IsDefined() || child.IsNull())
    throw Error(file_ + ": missing field '" + child_path + "'");
  return YamlNode(child, file_, child_path);
}

YamlNode YamlNode::operator[](std::size_t i) const {
  if (!node_.IsSequence() || i >= node_.size()) fail("expected a sequence with element " + std::to_string(i));
  return YamlNode(node_[i], file_, path_ + "[" + std::to_string(i) + "]");
}

bool YamlNode::has(const std::string& key) const {
  return node_.IsMap() && node_[key].IsDefined() && !node_[key].IsNull();
}

std::size_t YamlNode::size() const {
  if (!node_.IsSequence()) fail("expected a sequence");
  return node_.size();
}

std::vector<std::string> YamlNode::keys() const {
  if (!node_.IsMap()) fail("expected a map");
  std::vector<std::string> out;
  for (const auto& kv : node_) out.push_back(kv.first.as<std::string>());
  return out;
}

double YamlNode::as_finite() const {
  const double v = as<double>("a finite number");
  if (!std::isfinite(v)) fail("expected a finite number");
  return v;
}

std::vector<double> YamlNode::as_numbers(std::size_t n) const {
  if (!node_.IsSequence()) fail(n ? "expected a list of " + std::to_string(n) + " numbers" : "expected a list of numbers");
  if (n && node_.size() != n)
    fail("expected " + std::to_string(n) + " numbers, got " + std::to_string(node_.size()));
  std::vector<double> out;
  for (std::size_t i = 0; i < node_.size(); ++i) out.push_back((*this)[i].as_finite());
  return out;
}

void YamlNode::fail(const std::string& message) const {
  std::string shown;
  if (node_.IsScalar()) shown = ", got '" + node_.Scalar() + "'";
  const int line = node_.Mark().line;
  throw Error(file_ + (line >= 0 ? ":" + std::to_string(line + 1) : std::string()) + ": field '" +
              (path_.empty() ? std::string("<root>") : path_) + "': " + message + shown);
}

void YamlNode::check_keys(const std::vector<std::string>& allowed) const {
  if (!node_.IsMap()) fail("expected a map");
  for (const auto& kv : node_) {
    const std::string key = kv.first.as<std::string>();
    if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
    std::string list;
    for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
    throw Error(file_ + ":" + std::to_string(kv.first.Mark().line + 1) + ": field '" +
                (path_.empty() ? std::string("<root>") : path_) + "': unknown field '" + key +
                "' (expected one of: " + list + ")");
  }
}

YamlNode load_yaml_string(const std::string& text, const std::string& name) {
  try {
    return YamlNode(YAML::Load(text), name, "");
  } catch (const YAML::Exception& e) {
    throw Error(name + ":" + std::to_string(e.mark.line + 1) + ": invalid YAML: " + e.msg);
  }
}

YamlNode load_yaml_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error(path + ": cannot open file");
  std::stringstream ss;
  ss << in.rdbuf();
  return load_yaml_string(ss.str(), path);
}

}  // namespace tg
